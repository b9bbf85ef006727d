// MotionTree (motion_tree.hpp) against formulas and hand compositions:
//  - each motion law's theta, rate, accel against its closed form (1e-14), rates also against central
//    differences of theta (1e-6: truncation h^2 theta''' ~ 1e-8, round-off eps / h ~ 1e-10);
//  - a flap hinged on a rolling, pitched, offset wing against the matrices composed by hand (1e-14);
//  - the background-frame velocity of a flap point against finite differences of its position (1e-7);
//  - every input error names the key it came from.
#include "wingrock/fullorder/motion_tree.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

namespace wingrock::fullorder {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

MotionNodeSpec node(std::string name, std::string parent, MotionLaw law) {
  MotionNodeSpec spec;
  spec.key = "motion." + name;
  spec.name = std::move(name);
  spec.parent = std::move(parent);
  spec.law = std::move(law);
  return spec;
}

// theta' and theta'' of the node by central differences of theta.
void expect_rates_match_differences(const MotionTree& tree, std::size_t i, double t) {
  const double h = 1e-5;
  const AngleState s = tree.angle(i, t);
  const double tp = tree.angle(i, t + h).theta, tm = tree.angle(i, t - h).theta;
  EXPECT_NEAR(s.rate, (tp - tm) / (2 * h), 1e-6 * (1 + std::abs(s.rate))) << "t = " << t;
  EXPECT_NEAR(s.accel, (tree.angle(i, t + h).rate - tree.angle(i, t - h).rate) / (2 * h),
              1e-6 * (1 + std::abs(s.accel)))
      << "t = " << t;
}

TEST(MotionTree, EachLawFollowsItsFormula) {
  MotionLaw fixed;
  fixed.theta0 = 0.25;
  MotionLaw fourier;  // seed 000: phi = 20 deg sin(2 pi 4 t), plus a mean and a second harmonic
  fourier.kind = MotionLawKind::fourier;
  fourier.frequency = 4.0;
  fourier.a0 = 0.05;
  fourier.cos_coefficients = {0.0, 0.02};
  fourier.sin_coefficients = {20 * kDeg};
  MotionLaw flap;  // seed 000's flap: eta = 5 deg (3 s^2 - 2 s^3), s = t / 0.1 s, held after 0.1 s
  flap.kind = MotionLawKind::polynomial;
  const double eta = 5 * kDeg, T = 0.1;
  flap.polynomial = {0.0, 0.0, 3 * eta / (T * T), -2 * eta / (T * T * T)};
  flap.hold_after = T;
  MotionLaw conical;  // rotary balance at Omega = 3 rad/s
  conical.kind = MotionLawKind::constant_rate;
  conical.theta0 = 0.1;
  conical.rate = 3.0;
  MotionLaw sweep;  // seed 002: 0.5 deg/s from -10 to 30 deg
  sweep.kind = MotionLawKind::ramp;
  sweep.theta0 = -10 * kDeg;
  sweep.rate = 0.5 * kDeg;
  sweep.theta_end = 30 * kDeg;
  const MotionTree tree({node("a", "", fixed), node("b", "", fourier), node("c", "", flap), node("d", "", conical),
                         node("e", "", sweep)});

  EXPECT_EQ(tree.angle(0, 3.0).theta, 0.25);
  EXPECT_EQ(tree.angle(0, 3.0).rate, 0.0);

  for (double t : {0.0, 0.013, 0.2, 1.37}) {
    const double w = 2 * kPi * 4.0;
    EXPECT_NEAR(tree.angle(1, t).theta, 0.05 + 0.02 * std::cos(2 * w * t) + 20 * kDeg * std::sin(w * t), 1e-14);
    EXPECT_NEAR(tree.angle(1, t).rate, -0.02 * 2 * w * std::sin(2 * w * t) + 20 * kDeg * w * std::cos(w * t), 1e-12);
    EXPECT_NEAR(tree.angle(1, t).accel,
                -0.02 * 4 * w * w * std::cos(2 * w * t) - 20 * kDeg * w * w * std::sin(w * t), 1e-10);
    expect_rates_match_differences(tree, 1, t);
  }

  EXPECT_NEAR(tree.angle(2, 0.05).theta, eta / 2, 1e-15);
  EXPECT_NEAR(tree.angle(2, 0.05).rate, 1.5 * eta / T, 1e-13);  // 6 eta s (1 - s) / T at s = 1/2
  EXPECT_NEAR(tree.angle(2, 0.025).accel, (6 * eta - 12 * eta * 0.25) / (T * T), 1e-11);
  EXPECT_NEAR(tree.angle(2, T).theta, eta, 1e-15);
  expect_rates_match_differences(tree, 2, 0.03);
  EXPECT_NEAR(tree.angle(2, 0.5).theta, eta, 1e-15);  // held
  EXPECT_EQ(tree.angle(2, 0.5).rate, 0.0);
  EXPECT_EQ(tree.angle(2, 0.5).accel, 0.0);

  EXPECT_NEAR(tree.angle(3, 2.0).theta, 6.1, 1e-15);
  EXPECT_EQ(tree.angle(3, 2.0).rate, 3.0);

  EXPECT_NEAR(tree.angle(4, 30.0).theta, 5 * kDeg, 1e-15);
  EXPECT_EQ(tree.angle(4, 30.0).rate, 0.5 * kDeg);
  EXPECT_NEAR(tree.angle(4, 100.0).theta, 30 * kDeg, 1e-15);  // reached after 80 s, then held
  EXPECT_EQ(tree.angle(4, 100.0).rate, 0.0);
}

// background -> wing (pitched by the sting incidence, offset, rolling about the tunnel x axis) -> flap
// (hinged at its leading edge, deflecting by a polynomial).
MotionTree rig() {
  MotionLaw roll;
  roll.kind = MotionLawKind::fourier;
  roll.frequency = 4.0;
  roll.sin_coefficients = {20 * kDeg};
  MotionNodeSpec wing = node("wing", "", roll);
  wing.pose = RigidTransform::from_translation({0.0, 0.0, 0.1}) *
              RigidTransform::rotation_about_axis({0, 0, 0}, {0, 1, 0}, 17 * kDeg);
  wing.axis_origin = {0.2, 0.0, 0.1};
  wing.axis_direction = {2.0, 0.0, 0.0};
  MotionLaw deflect;
  deflect.kind = MotionLawKind::polynomial;
  deflect.polynomial = {0.0, 0.4, -1.0};
  MotionNodeSpec flap = node("flap", "wing", deflect);
  flap.axis_origin = {-0.3, 0.05, 0.0};
  flap.axis_direction = {0.1, 1.0, 0.0};
  return MotionTree({flap, wing});  // children may come before their parents
}

TEST(MotionTree, FlapOnRollingWingMatchesTheHandComposition) {
  const MotionTree tree = rig();
  const std::size_t wing = tree.index("wing"), flap = tree.index("flap");
  ASSERT_EQ(tree.order(), (std::vector<std::size_t>{wing, flap}));
  const double t = 0.0371;
  const double phi = 20 * kDeg * std::sin(2 * kPi * 4 * t), eta = 0.4 * t - t * t;

  // By hand: x_bg = o_w + Rx(phi) (P y_wing - o_w), P y = Ry(17 deg) y + (0, 0, 0.1);
  //          y_wing = o_f + Rh(eta) (y_flap - o_f).
  const auto rx = [](double a) {
    Eigen::Matrix3d r;
    r << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
    return r;
  };
  Eigen::Matrix3d ry;
  const double th = 17 * kDeg;
  ry << std::cos(th), 0, std::sin(th), 0, 1, 0, -std::sin(th), 0, std::cos(th);
  const Eigen::Vector3d hinge = Eigen::Vector3d(0.1, 1.0, 0.0).normalized();
  const Eigen::Vector3d o_f(-0.3, 0.05, 0.0), o_w(0.2, 0.0, 0.1);
  const Eigen::Vector3d y(-0.35, 0.12, 0.01);  // a flap point
  const Eigen::Vector3d y_wing = o_f + rodrigues_rotation(hinge, eta) * (y - o_f);
  const Eigen::Vector3d expected = o_w + rx(phi) * (ry * y_wing + Eigen::Vector3d(0, 0, 0.1) - o_w);

  const Vec3 got = tree.transform(flap, t).apply({y[0], y[1], y[2]});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 1e-14);
  const std::vector<RigidTransform> all = tree.transforms(t);
  const Vec3 got_all = all[flap].apply({y[0], y[1], y[2]});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got_all[c], expected[c], 1e-14);

  // The flap's hinge in the background: carried by the wing.
  const AxisLine line = tree.axis(flap, t);
  const Eigen::Vector3d hinge_origin = o_w + rx(phi) * (ry * o_f + Eigen::Vector3d(0, 0, 0.1) - o_w);
  const Eigen::Vector3d hinge_direction = rx(phi) * ry * hinge;
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(line.origin[c], hinge_origin[c], 1e-14);
    EXPECT_NEAR(line.direction[c], hinge_direction[c], 1e-14);
  }
  EXPECT_EQ(tree.subtree(wing), (std::vector<std::size_t>{wing, flap}));
  EXPECT_EQ(tree.subtree(flap), (std::vector<std::size_t>{flap}));
  EXPECT_EQ(tree.parent(flap), static_cast<long>(wing));
  EXPECT_EQ(tree.parent(wing), -1);
}

TEST(MotionTree, VelocityMatchesFiniteDifferencesOfPositions) {
  const MotionTree tree = rig();
  const std::size_t wing = tree.index("wing"), flap = tree.index("flap");
  const Vec3 y{-0.35, 0.12, 0.01};
  for (double t : {0.0, 0.0371, 0.11}) {
    for (std::size_t i : {wing, flap}) {
      const double h = 1e-6;
      const Vec3 xp = tree.transform(i, t + h).apply(y), xm = tree.transform(i, t - h).apply(y);
      const Vec3 x = tree.transform(i, t).apply(y);
      const Vec3 v = tree.velocity(i, t).at(x);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[c], (xp[c] - xm[c]) / (2 * h), 1e-7) << "node " << i << " t " << t;
    }
  }
}

TEST(MotionTree, FreeNodesTakeTheStateTheyAreGiven) {
  MotionLaw free;
  free.kind = MotionLawKind::free_roll;
  free.theta0 = 5 * kDeg;
  free.free_roll.inertia = 0.01;
  MotionTree tree({node("wing", "", free)});
  ASSERT_EQ(tree.free_dofs(), (std::vector<std::size_t>{0}));
  EXPECT_EQ(tree.free_initial(0).theta, 5 * kDeg);
  EXPECT_EQ(tree.angle(0, 7.0).theta, 5 * kDeg);
  tree.set_free_state(0, {0.3, -1.0, 2.0});
  EXPECT_EQ(tree.angle(0, 7.0).rate, -1.0);
  const Vec3 p = tree.transform(0, 0.0).apply({0, 1, 0});
  EXPECT_NEAR(p[1], std::cos(0.3), 1e-15);
  EXPECT_NEAR(p[2], std::sin(0.3), 1e-15);  // right wing down
  EXPECT_NEAR(tree.velocity(0, 0.0).angular_velocity[0], -1.0, 1e-15);
}

// The rig in body axes (x forward, y starboard, z down; docs/conventions.md): the wing at incidence theta
// rolls by phi about body x. The free stream seen in the rolled body axes must give
// tan(alpha) = tan(theta) cos(phi) and sin(beta) = sin(theta) sin(phi) (beta > 0 for phi > 0, right wing
// down). With the axis along the free stream instead (constant_rate: rotary balance), the angle between
// body x and the free stream stays theta (conical motion). Tolerance 1e-14 (round-off of the rotations).
TEST(MotionTree, RollSignsAndConicalRotationFollowTheConventions) {
  const double theta = 17 * kDeg;
  const Eigen::Vector3d stream(std::cos(theta), 0.0, std::sin(theta));  // unit free stream in the tunnel frame
  MotionLaw roll;
  roll.kind = MotionLawKind::fourier;
  roll.frequency = 1.0;
  roll.sin_coefficients = {40 * kDeg};
  MotionLaw conical;
  conical.kind = MotionLawKind::constant_rate;
  conical.rate = 2.0;
  MotionNodeSpec spun = node("spun", "", conical);
  spun.axis_direction = {stream[0], stream[1], stream[2]};
  const MotionTree tree({node("rolled", "", roll), spun});
  for (double t : {0.05, 0.2, 0.61}) {
    const double phi = 40 * kDeg * std::sin(2 * kPi * t);
    const Eigen::Vector3d v = tree.transform(0, t).rotation.transpose() * stream;  // free stream, body axes
    EXPECT_NEAR(v[2] / v[0], std::tan(theta) * std::cos(phi), 1e-14);
    EXPECT_NEAR(v[1], std::sin(theta) * std::sin(phi), 1e-14);
    const Eigen::Vector3d body_x = tree.transform(1, t).rotation.col(0);
    EXPECT_NEAR(body_x.dot(stream), std::cos(theta), 1e-14);
    EXPECT_GT(std::abs(body_x[1]), 0.0);  // ... while body x itself cones about the stream
  }
}

// The MotionError message of building a tree from `specs`.
std::string error_of(std::vector<MotionNodeSpec> specs) {
  try {
    MotionTree tree(std::move(specs));
  } catch (const MotionError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MotionTree, InputErrorsNameTheKey) {
  const MotionLaw fixed;
  EXPECT_EQ(error_of({node("wing", "", fixed), node("flap", "wingg", fixed)}),
            "motion.flap: parent 'wingg' is not a motion node (did you mean 'wing'?)");
  EXPECT_EQ(error_of({node("wing", "flap", fixed), node("flap", "wing", fixed)}),
            "motion.wing -> motion.flap -> motion.wing: the motion tree has a loop");
  EXPECT_EQ(error_of({node("wing", "wing", fixed)}), "motion.wing -> motion.wing: the motion tree has a loop");

  MotionLaw free;
  free.kind = MotionLawKind::free_roll;
  EXPECT_EQ(error_of({node("wing", "", free)}), "motion.wing.inertia: free_roll needs inertia > 0 kg m^2 (got 0)");
  free.free_roll.inertia = 0.02;
  free.free_roll.coulomb_friction = -3.5;
  EXPECT_NE(error_of({node("wing", "", free)}).find("motion.wing.coulomb_friction: must be >= 0"), std::string::npos);
  free.free_roll.coulomb_friction = 3.5;
  free.free_roll.viscous_friction = -1;
  EXPECT_NE(error_of({node("wing", "", free)}).find("motion.wing.viscous_friction: must be >= 0"), std::string::npos);
  free.free_roll.viscous_friction = 0;
  free.free_roll.angle_min = 0.5;
  free.free_roll.angle_max = 0.5;
  EXPECT_NE(error_of({node("wing", "", free)}).find("motion.wing.angle_min / motion.wing.angle_max: limits need min < max"),
            std::string::npos);
  free.free_roll.angle_min = 0.1;
  free.free_roll.angle_max = 0.5;
  EXPECT_NE(error_of({node("wing", "", free)}).find("motion.wing.theta0: initial angle 0 rad lies outside"),
            std::string::npos);

  MotionNodeSpec axis = node("wing", "", fixed);
  axis.axis_direction = {0, 0, 0};
  EXPECT_NE(error_of({axis}).find("motion.wing.axis_direction: the rotation axis needs a direction of non-zero"),
            std::string::npos);

  MotionNodeSpec pose = node("wing", "", fixed);
  pose.pose.rotation(0, 0) = 2.0;  // a scaling, not a rotation
  EXPECT_NE(error_of({pose}).find("motion.wing.pose: the static pose must be a proper rigid transform"),
            std::string::npos);
  pose.pose.rotation = -Eigen::Matrix3d::Identity();  // a reflection
  EXPECT_NE(error_of({pose}).find("motion.wing.pose:"), std::string::npos);

  MotionLaw fourier;
  fourier.kind = MotionLawKind::fourier;
  EXPECT_EQ(error_of({node("wing", "", fourier)}), "motion.wing.frequency: fourier needs frequency > 0 Hz (got 0)");
  MotionLaw ramp;
  ramp.kind = MotionLawKind::ramp;
  ramp.theta_end = 1.0;
  ramp.rate = -0.1;
  EXPECT_NE(error_of({node("wing", "", ramp)}).find("motion.wing.rate: a ramp from theta0"), std::string::npos);
  EXPECT_EQ(error_of({node("wing", "", fixed), node("wing", "", fixed)}),
            "motion.wing: motion node name 'wing' is already used by motion.wing");

  try {
    (void)motion_law_kind_from_string("fourrier", "motion.wing.law");
    FAIL() << "no error";
  } catch (const MotionError& e) {
    EXPECT_NE(std::string(e.what()).find("motion.wing.law: unknown motion law 'fourrier'"), std::string::npos);
  }
  const MotionTree tree({node("wing", "", fixed)});
  try {
    (void)tree.index("wnig");
    FAIL() << "no error";
  } catch (const MotionError& e) {
    EXPECT_EQ(std::string(e.what()), "motion node 'wnig' not found (did you mean 'wing'?)");
  }
}

}  // namespace
}  // namespace wingrock::fullorder
