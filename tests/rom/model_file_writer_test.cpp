// Model-file writer: what model_file_toml writes reads back (parse_model) to the same model, number for
// number, for every family; the embedded [fit] report is kept uninterpreted; models the format cannot
// express are refused.

#include "wingrock/rom/model_file_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wingrock/rom/derivative_model.hpp"
#include "wingrock/rom/lag_model.hpp"
#include "wingrock/rom/model_file.hpp"
#include "wingrock/rom/polynomial_model.hpp"

namespace wingrock::rom {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

RigParameters rig() {
  RigParameters r;
  r.inertia = 0.04396848;
  r.span = 0.3875;
  r.area = 0.211;
  r.density = 1.225;
  r.speed = 25.0 / 3.0;  // not a short decimal
  r.friction_viscous = 1.0 / 7.0;
  r.friction_coulomb = 0.1 + 0.2;
  r.coulomb_rate_scale = 2e-3;
  return r;
}

// Alpha nodes as the campaign holds them (degrees converted to rad) plus one that is not a degree
// decimal at all.
std::vector<double> alpha_grid() { return {12.5 * kDeg, 20.0 * kDeg, 27.3 * kDeg, 0.6123456789012345}; }

AlphaCoefficient table(std::vector<double> values, Interpolation method = Interpolation::linear) {
  return AlphaCoefficient::table(Table1D(alpha_grid(), std::move(values), method, OutOfRange::clamp));
}

double cl_of(const RollModel& m, const RigParameters& r, double alpha, double phi, double p, double internal) {
  ModelEvaluation e;
  const Eigen::VectorXd params = m.default_parameters();
  e.resize(m.num_internal_states(), static_cast<int>(params.size()));
  std::vector<double> x(static_cast<std::size_t>(m.num_internal_states()), internal);
  m.evaluate({alpha, r.speed, r.density, r.span}, {phi, p, x},
             std::span<const double>(params.data(), static_cast<std::size_t>(params.size())), false, e);
  return e.cl;
}

// The reference is the in-memory model itself: the written text must reproduce every coefficient,
// grid node and rig number bit for bit (tolerance 0), hence every evaluation.
void expect_same(const RollModel& a, const RigParameters& ra, const ModelDefinition& b) {
  EXPECT_EQ(b.model->kind(), a.kind());
  EXPECT_EQ(b.rig.inertia, ra.inertia);
  EXPECT_EQ(b.rig.span, ra.span);
  EXPECT_EQ(b.rig.area, ra.area);
  EXPECT_EQ(b.rig.density, ra.density);
  EXPECT_EQ(b.rig.speed, ra.speed);
  EXPECT_EQ(b.rig.friction_coulomb, ra.friction_coulomb);
  EXPECT_EQ(b.rig.friction_viscous, ra.friction_viscous);
  EXPECT_EQ(b.rig.coulomb_rate_scale, ra.coulomb_rate_scale);
  EXPECT_EQ(b.model->parameter_names(), a.parameter_names());
  EXPECT_EQ(b.model->default_parameters(), a.default_parameters());
  EXPECT_EQ(b.model->alpha_breakpoints(), a.alpha_breakpoints());
  for (double alpha : {5.0, 12.5, 16.0, 27.3, 30.0, 40.0})
    for (double phi : {-0.7, 0.0, 0.31})
      EXPECT_EQ(cl_of(*b.model, b.rig, alpha * kDeg, phi, -1.3, 0.01), cl_of(a, ra, alpha * kDeg, phi, -1.3, 0.01))
          << "alpha " << alpha << " phi " << phi;
}

void expect_same_coefficient(const AlphaCoefficient& a, const AlphaCoefficient& b) {
  ASSERT_EQ(a.is_table(), b.is_table());
  if (!a.is_table()) {
    EXPECT_EQ(a.scalar_value(), b.scalar_value());
    return;
  }
  EXPECT_EQ(a.tabulated()->grid(), b.tabulated()->grid());
  EXPECT_EQ(a.tabulated()->values(), b.tabulated()->values());
  EXPECT_EQ(a.tabulated()->method(), b.tabulated()->method());
}

TEST(ModelFileWriter, DerivativeModelRoundTripsExactly) {
  const DerivativeModel m(table({0.001, -0.002, 1.0 / 3.0, 0.0}), table({-0.03, -0.05, -0.04, std::sqrt(2.0) / 100}),
                          AlphaCoefficient::scalar(-0.2 / 3.0));
  const std::string text = model_file_toml(rig(), m);
  const ModelDefinition d = parse_model(text, "written.toml");
  expect_same(m, rig(), d);
  const auto& back = dynamic_cast<const DerivativeModel&>(*d.model);
  expect_same_coefficient(m.cl0(), back.cl0());
  expect_same_coefficient(m.cl_phi(), back.cl_phi());
  expect_same_coefficient(m.cl_p(), back.cl_p());
  // The alpha nodes that came from degrees are written as those degrees.
  EXPECT_NE(text.find("alpha_deg = [12.5, 20.0, 27.3, "), std::string::npos) << text;
}

TEST(ModelFileWriter, PolynomialModelRoundTripsExactly) {
  std::vector<PolynomialTerm> terms;
  terms.push_back({"c_1_0", 1, 0, false, false, table({-0.03, -0.045, -0.055, -0.06}, Interpolation::monotone_cubic)});
  terms.push_back({"damping", 0, 1, false, false, AlphaCoefficient::scalar(-0.2)});
  terms.push_back({"", 0, 1, true, false, table({-0.3, 0.1, 0.2 / 3.0, 1e-17}, Interpolation::monotone_cubic)});
  terms.push_back({"", 1, 1, false, true, AlphaCoefficient::scalar(7.0 / 9.0)});
  const PolynomialModel m(terms);
  const ModelDefinition d = parse_model(model_file_toml(rig(), m), "written.toml");
  expect_same(m, rig(), d);
  const auto& back = dynamic_cast<const PolynomialModel&>(*d.model);
  ASSERT_EQ(back.terms().size(), m.terms().size());
  for (std::size_t k = 0; k < m.terms().size(); ++k) {
    EXPECT_EQ(back.terms()[k].name, m.terms()[k].name);
    EXPECT_EQ(back.terms()[k].phi_power, m.terms()[k].phi_power);
    EXPECT_EQ(back.terms()[k].phat_power, m.terms()[k].phat_power);
    EXPECT_EQ(back.terms()[k].abs_phi, m.terms()[k].abs_phi);
    EXPECT_EQ(back.terms()[k].abs_phat, m.terms()[k].abs_phat);
    expect_same_coefficient(m.terms()[k].coef, back.terms()[k].coef);
  }
}

TEST(ModelFileWriter, ScalarOnlyModelNeedsNoTables) {
  const DerivativeModel m(AlphaCoefficient::scalar(0.0), AlphaCoefficient::scalar(-0.04), AlphaCoefficient::scalar(-0.3));
  const std::string text = model_file_toml(rig(), m);
  EXPECT_EQ(text.find("[tables]"), std::string::npos) << text;
  expect_same(m, rig(), parse_model(text));
}

TEST(ModelFileWriter, LagModelWithStaticTableRoundTripsExactly) {
  const std::vector<double> phi = {-40 * kDeg, -12.5 * kDeg, 0.0, 0.2345678901234567, 40 * kDeg};
  const std::vector<std::vector<double>> rows = {{0.02, 0.012, 0.0, -0.012, -0.02},
                                                 {0.03, 0.018, 1e-3 / 3, -0.018, -0.03},
                                                 {0.04, 0.024, 0.0, -0.024, -0.04},
                                                 {0.05, 0.03, 0.0, -0.03 / 7, -0.05}};
  const LagModel m(StaticTable(alpha_grid(), phi, rows, Interpolation::linear), AlphaCoefficient::scalar(-0.3),
                   table({0.01, 0.02, 0.03, 0.1 / 3}), table({0.0, 0.01, 0.02 / 3, 0.005}));
  const ModelDefinition d = parse_model(model_file_toml(rig(), m), "written.toml");
  expect_same(m, rig(), d);
  const auto& back = dynamic_cast<const LagModel&>(*d.model);
  EXPECT_EQ(back.cl_static().alpha_grid(), m.cl_static().alpha_grid());
  EXPECT_EQ(back.cl_static().phi_grid(), m.cl_static().phi_grid());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(back.cl_static().rows()[i].values(), rows[i]);
  expect_same_coefficient(m.tau1(), back.tau1());
  expect_same_coefficient(m.tau2(), back.tau2());
  // Internal-state rates too (they carry tau1, tau2 and the static table).
  ModelEvaluation ea, eb;
  ea.resize(1, 4);
  eb.resize(1, 4);
  const Eigen::VectorXd params = m.default_parameters();
  const std::span<const double> ps(params.data(), 4);
  const std::vector<double> x = {0.004};
  m.evaluate({22 * kDeg, 25.0 / 3.0, 1.225, 0.3875}, {0.1, 0.7, x}, ps, false, ea);
  back.evaluate({22 * kDeg, 25.0 / 3.0, 1.225, 0.3875}, {0.1, 0.7, x}, ps, false, eb);
  EXPECT_EQ(ea.internal_rate[0], eb.internal_rate[0]);
}

TEST(ModelFileWriter, DegreesTextIsShortestExact) {
  EXPECT_EQ(degrees_text(20 * kDeg), "20.0");
  EXPECT_EQ(degrees_text(-12.5 * kDeg), "-12.5");
  EXPECT_EQ(degrees_text(0.0), "0.0");
  // An angle that is no short decimal of degrees still reads back to the same double (tolerance 0).
  for (double rad : {0.6123456789012345, 1e-7, -2.9, 0.30000000000000004}) {
    const std::string s = degrees_text(rad);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr) * kDeg, rad) << s;
  }
}

TEST(ModelFileWriter, HeaderCommentAndFitReportAreKept) {
  ModelFileWriteOptions options;
  options.header_comment = "Identified by wingrock identify\nfrom campaign.h5";
  options.fit_toml =
      "[fit]\nfamily = \"derivative\"\nnrmse = 0.012345678901234568\nholdout_nrmse = nan\n"
      "records = [\"a\", \"b\"]\n\n[[fit.groups]]\nalpha_deg = 20.0\ncorrelation = [[1.0, -0.5], [-0.5, 1.0]]\n";
  const DerivativeModel m(AlphaCoefficient::scalar(0.0), AlphaCoefficient::scalar(-0.04), AlphaCoefficient::scalar(-0.3));
  const std::string text = model_file_toml(rig(), m, options);
  EXPECT_EQ(text.rfind("# Identified by wingrock identify\n# from campaign.h5\n", 0), 0u) << text;
  const ModelDefinition d = parse_model(text, "written.toml");
  expect_same(m, rig(), d);
  // Resolved TOML keeps the report (not interpreted) and is a fixed point of read -> resolve.
  EXPECT_NE(d.resolved_toml.find("[fit]"), std::string::npos) << d.resolved_toml;
  EXPECT_NE(d.resolved_toml.find("nrmse = 0.012345678901234568"), std::string::npos) << d.resolved_toml;
  EXPECT_NE(d.resolved_toml.find("[[fit.groups]]"), std::string::npos) << d.resolved_toml;
  EXPECT_NE(d.resolved_toml.find("holdout_nrmse = nan"), std::string::npos) << d.resolved_toml;
  const ModelDefinition again = parse_model(d.resolved_toml, "written.toml");
  EXPECT_EQ(again.resolved_toml, d.resolved_toml);
  expect_same(m, rig(), again);
}

TEST(ModelFileWriter, ReaderRejectsAFitThatIsNotATable) {
  const DerivativeModel m(AlphaCoefficient::scalar(0.0), AlphaCoefficient::scalar(-0.04), AlphaCoefficient::scalar(-0.3));
  const std::string text = "fit = 3\n" + model_file_toml(rig(), m);
  try {
    parse_model(text, "bad.toml");
    ADD_FAILURE() << "accepted fit = 3";
  } catch (const ModelFileError& e) {
    EXPECT_EQ(e.key(), "fit");
    EXPECT_EQ(e.line(), 1);
  }
}

TEST(ModelFileWriter, RefusesWhatTheFormatCannotExpress) {
  // Two alpha grids (the format has one [tables] grid).
  const AlphaCoefficient other = AlphaCoefficient::table(
      Table1D({10 * kDeg, 30 * kDeg}, {0.1, 0.2}, Interpolation::linear, OutOfRange::clamp));
  EXPECT_THROW(model_file_toml(rig(), DerivativeModel(table({0, 0, 0, 0}), other, AlphaCoefficient::scalar(0))),
               std::invalid_argument);
  // Two interpolation methods.
  EXPECT_THROW(model_file_toml(rig(), DerivativeModel(table({0, 0, 0, 0}), table({0, 0, 0, 0}, Interpolation::monotone_cubic),
                                                       AlphaCoefficient::scalar(0))),
               std::invalid_argument);
  // A coefficient that extrapolates in alpha (model files clamp).
  const AlphaCoefficient extrapolating = AlphaCoefficient::table(
      Table1D(alpha_grid(), {0, 0, 0, 0}, Interpolation::linear, OutOfRange::extrapolate_linear));
  EXPECT_THROW(model_file_toml(rig(), DerivativeModel(extrapolating, table({0, 0, 0, 0}), AlphaCoefficient::scalar(0))),
               std::invalid_argument);
  const DerivativeModel ok(AlphaCoefficient::scalar(0.0), AlphaCoefficient::scalar(-0.04), AlphaCoefficient::scalar(-0.3));
  // A report that is not TOML, or defines more than [fit].
  EXPECT_THROW(model_file_toml(rig(), ok, {"", "[fit\n"}), std::invalid_argument);
  EXPECT_THROW(model_file_toml(rig(), ok, {"", "[fit]\na = 1\n[rig]\nspan = 1.0\n"}), std::invalid_argument);
  EXPECT_THROW(model_file_toml(rig(), ok, {"", "kind = \"lag\"\n"}), std::invalid_argument);
  // An invalid rig.
  RigParameters bad = rig();
  bad.inertia = 0.0;
  EXPECT_THROW(model_file_toml(bad, ok), std::invalid_argument);
}

}  // namespace
}  // namespace wingrock::rom
