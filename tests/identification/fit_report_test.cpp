#include "wingrock/identification/fit_report.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace wingrock::identification {
namespace {

// Reference: AIC = n ln(SSR/n) + 2k, BIC = n ln(SSR/n) + k ln n, sigma^2 = SSR/(n-k), by hand.
TEST(InformationCriteria, MatchTheDefinitions) {
  const InformationCriteria c = information_criteria(2.5, 100, 4);
  EXPECT_DOUBLE_EQ(c.sigma2, 2.5 / 96.0);
  EXPECT_NEAR(c.aic, 100.0 * std::log(0.025) + 8.0, 1e-12);
  EXPECT_NEAR(c.bic, 100.0 * std::log(0.025) + 4.0 * std::log(100.0), 1e-12);
  EXPECT_TRUE(std::isnan(information_criteria(1.0, 3, 3).sigma2));
}

// Pooled NRMSE of two records with equal range is the rms over all samples divided by the range.
TEST(FitReport, PoolsNrmseAndSeparatesHoldout) {
  FitReport report;
  AlphaFit g;
  g.records = {{"a", 100, 0.02, 0.02 / 0.5, false}, {"b", 300, 0.01, 0.01 / 0.5, false},
               {"c", 50, 0.03, 0.03 / 0.5, true}};
  g.aic = -10.0;
  g.bic = -7.0;
  report.groups = {g, g};
  EXPECT_NEAR(report.nrmse(), std::sqrt((100 * 4e-4 + 300 * 1e-4) / 400.0) / 0.5, 1e-14);
  EXPECT_NEAR(report.holdout_nrmse(), 0.06, 1e-14);
  EXPECT_DOUBLE_EQ(report.aic(), -20.0);
  EXPECT_DOUBLE_EQ(report.bic(), -14.0);
}

AlphaFit two_parameter_fit(double correlation, double relative_std) {
  AlphaFit fit;
  fit.alpha = 25.0 * M_PI / 180.0;
  fit.observations = 1000;
  fit.parameters = {{"tau1_s", {0.02, 0.02 * relative_std}}, {"tau2_s", {0.02, 0.001}}};
  fit.correlation = Eigen::Matrix2d{{1.0, correlation}, {correlation, 1.0}};
  return fit;
}

// A perfect fit (rms 0) still pools to NRMSE 0 when the records carry their range.
TEST(FitReport, PerfectFitPoolsToZeroWithRecordedRanges) {
  FitReport report;
  AlphaFit g;
  RecordResidual r{"exact", 100, 0.0, 0.0, false};
  r.range = 0.4;
  g.records = {r};
  report.groups = {g};
  EXPECT_EQ(report.nrmse(), 0.0);
}

TEST(Identifiability, FlagsCorrelatedAndPoorlyDeterminedParameters) {
  AlphaFit separable = two_parameter_fit(0.3, 0.01);
  append_identifiability_warnings(separable);
  EXPECT_TRUE(separable.warnings.empty());

  AlphaFit correlated = two_parameter_fit(-0.995, 0.6);
  append_identifiability_warnings(correlated);
  ASSERT_EQ(correlated.warnings.size(), 2u);
  EXPECT_NE(correlated.warnings[0].find("tau1_s is poorly determined"), std::string::npos);
  EXPECT_NE(correlated.warnings[1].find("not separable"), std::string::npos);
  EXPECT_NE(correlated.warnings[1].find("alpha 25 deg"), std::string::npos);

  // A table entry ~0 by symmetry (Cl_st(0) = 1e-5 +- 1.5e-5 in a table reaching 0.05): judged against the
  // table's scale it is well determined (0.03 %); without a scale it would be 150 % of its value.
  AlphaFit table = two_parameter_fit(0.3, 0.01);
  ParameterEstimate entry;
  entry.name = "cl_st[0]";
  entry.estimate = {1e-5, 1.5e-5};
  table.parameters.push_back(entry);
  table.correlation = Eigen::Matrix3d::Identity();
  AlphaFit unscaled = table;
  table.parameters.back().scale = 0.05;
  append_identifiability_warnings(table);
  EXPECT_TRUE(table.warnings.empty()) << table.warnings.front();
  append_identifiability_warnings(unscaled);
  ASSERT_EQ(unscaled.warnings.size(), 1u);
  EXPECT_NE(unscaled.warnings[0].find("cl_st[0] is poorly determined (standard error 150 % of its value)"), std::string::npos);
  // A scaled entry that is poorly determined says against what.
  table.parameters.back().estimate.std = 0.02;
  table.warnings.clear();
  append_identifiability_warnings(table);
  ASSERT_EQ(table.warnings.size(), 1u);
  EXPECT_NE(table.warnings[0].find("40 % of its table's largest magnitude"), std::string::npos) << table.warnings[0];

  AlphaFit singular = two_parameter_fit(0.0, 0.01);
  singular.correlation.resize(0, 0);
  append_identifiability_warnings(singular);
  ASSERT_EQ(singular.warnings.size(), 1u);
  EXPECT_NE(singular.warnings[0].find("rank deficient"), std::string::npos);
}

}  // namespace
}  // namespace wingrock::identification
