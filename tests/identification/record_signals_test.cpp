#include "wingrock/identification/record_signals.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace wingrock::identification {
namespace {

// A three-point parabola reproduces a quadratic exactly, on any grid: reference y' = 2 a t + b.
TEST(Differentiate, ExactForQuadraticOnNonUniformGrid) {
  std::vector<double> t, y;
  for (int i = 0; i < 40; ++i) {
    const double ti = 0.05 * i + 0.01 * std::sin(3.0 * i);  // strictly increasing, uneven spacing
    t.push_back(ti);
    y.push_back(1.5 * ti * ti - 0.7 * ti + 0.2);
  }
  const std::vector<double> dy = differentiate(t, y);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(dy[i], 3.0 * t[i] - 0.7, 1e-11) << "at " << i;
}

// Central second-order differences of sin(w t) with N samples per period: interior error
// w^2 h^2 / 6 relative (Taylor), here (2 pi / 200)^2 / 6 = 1.6e-4; the one-sided ends are ~2x that.
TEST(Differentiate, SecondOrderOnSinusoid) {
  const double f = 1.3, w = 2.0 * std::numbers::pi * f;
  const int n_per_period = 200;
  std::vector<double> t, y;
  for (int i = 0; i <= 2 * n_per_period; ++i) {
    t.push_back(i / (n_per_period * f));
    y.push_back(std::sin(w * t.back()));
  }
  const std::vector<double> dy = differentiate(t, y);
  const double bound = std::pow(2.0 * std::numbers::pi / n_per_period, 2) / 6.0;
  for (std::size_t i = 1; i + 1 < t.size(); ++i) EXPECT_NEAR(dy[i] / w, std::cos(w * t[i]), 1.01 * bound);
  EXPECT_NEAR(dy.front() / w, 1.0, 2.01 * bound);
}

TEST(Differentiate, RejectsMismatchedInput) {
  const std::vector<double> t{0.0, 1.0, 2.0}, y{0.0, 1.0};
  EXPECT_THROW(differentiate(t, y), std::invalid_argument);
  EXPECT_THROW(differentiate(std::vector<double>{0.0}, std::vector<double>{1.0}), std::invalid_argument);
}

datasets::Record forced_record(bool with_p) {
  datasets::Record r;
  r.name = "forced";
  r.kind = datasets::RecordKind::forced;
  r.conditions.span = 0.3875;
  r.conditions.speed = 25.0;
  std::vector<double> t, phi, p, cl;
  for (int i = 0; i < 50; ++i) {
    t.push_back(0.01 * i);
    phi.push_back(0.1 * t.back() * t.back());
    p.push_back(42.0);  // deliberately not dphi/dt: the column must win
    cl.push_back(0.0);
  }
  r.columns = {{"t", t, "s"}, {"phi", phi, "rad"}, {"Cl", cl, "1"}};
  if (with_p) r.columns.push_back({"p", p, "rad/s"});
  return r;
}

TEST(RollRate, UsesThePColumnWhenPresentElseDifferentiates) {
  const datasets::Record with = forced_record(true), without = forced_record(false);
  EXPECT_EQ(roll_rate(with).front(), 42.0);
  const std::vector<double> p = roll_rate(without);
  EXPECT_NEAR(p[10], 0.2 * 0.1, 1e-12);  // d(0.1 t^2)/dt at t = 0.1
  const std::vector<double> p_hat = reduced_roll_rate(without);
  EXPECT_NEAR(p_hat[10], 0.02 * 0.3875 / 50.0, 1e-14);
}

TEST(RollRate, RefusesStaticRecordsNamingThem) {
  datasets::Record r;
  r.name = "sweep_a20";
  r.kind = datasets::RecordKind::static_points;
  try {
    roll_rate(r);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sweep_a20"), std::string::npos);
  }
}

}  // namespace
}  // namespace wingrock::identification
