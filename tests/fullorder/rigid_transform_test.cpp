// RigidTransform (rigid_transform.hpp) against hand-computed rotations and exact identities:
//  - quarter turns about the coordinate axes and about an offset axis, the 120-degree turn about (1,1,1)
//    (a cyclic permutation of the axes), Rodrigues against the closed-form matrix of a general axis;
//  - compose / inverse identities on general transforms to 1e-14 (round-off of a few 3x3 products);
//  - rigid-body velocity v0 + omega x (x - x0) against central finite differences of a moving transform
//    (tolerance 1e-8: truncation h^2 |omega|^3 |x| ~ 1e-11 plus round-off eps |x| / h ~ 1e-10).
#include "wingrock/fullorder/rigid_transform.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/LU>
#include <gtest/gtest.h>

namespace wingrock::fullorder {
namespace {

constexpr double kPi = std::numbers::pi;

void expect_near(const Vec3& a, const Vec3& b, double tol) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tol) << "component " << c;
}

RigidTransform general_transform(double angle, const Vec3& origin, const Vec3& direction, const Vec3& shift) {
  return RigidTransform::from_translation(shift) * RigidTransform::rotation_about_axis(origin, direction, angle);
}

TEST(RigidTransform, QuarterTurnsAboutTheCoordinateAxes) {
  const Vec3 o{0.0, 0.0, 0.0};
  // Right-handed: about z, x -> y; about x, y -> z; about y, z -> x.
  expect_near(RigidTransform::rotation_about_axis(o, {0, 0, 1}, kPi / 2).apply({1, 0, 0}), {0, 1, 0}, 1e-15);
  expect_near(RigidTransform::rotation_about_axis(o, {1, 0, 0}, kPi / 2).apply({0, 1, 0}), {0, 0, 1}, 1e-15);
  expect_near(RigidTransform::rotation_about_axis(o, {0, 1, 0}, kPi / 2).apply({0, 0, 1}), {1, 0, 0}, 1e-15);
  // The rig's roll: about body x by +phi, the right wing (+y) goes down (+z, z down).
  const double phi = 0.3;
  expect_near(RigidTransform::rotation_about_axis(o, {1, 0, 0}, phi).apply({0, 1, 0}),
              {0, std::cos(phi), std::sin(phi)}, 1e-15);
}

TEST(RigidTransform, OffsetAxisFixesItsPointsAndNeedsNoUnitDirection) {
  const RigidTransform t = RigidTransform::rotation_about_axis({1, 2, 0}, {0, 0, 5}, kPi / 2);
  expect_near(t.apply({2, 2, 0}), {1, 3, 0}, 1e-15);   // (1,0) from the axis -> (0,1) from it
  expect_near(t.apply({1, 2, 7}), {1, 2, 7}, 1e-15);   // on the axis: fixed
  expect_near(t.apply_vector({1, 0, 0}), {0, 1, 0}, 1e-15);  // vectors rotate, not translate
}

TEST(RigidTransform, CyclicPermutationAboutTheDiagonal) {
  const RigidTransform t = RigidTransform::rotation_about_axis({0, 0, 0}, {1, 1, 1}, 2 * kPi / 3);
  expect_near(t.apply({1, 0, 0}), {0, 1, 0}, 1e-15);
  expect_near(t.apply({0, 1, 0}), {0, 0, 1}, 1e-15);
  expect_near(t.apply({0, 0, 1}), {1, 0, 0}, 1e-15);
}

TEST(RigidTransform, RodriguesMatchesTheClosedFormMatrix) {
  // R_ij = cos a d_ij + (1 - cos a) n_i n_j - sin a e_ijk n_k.
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double a = 0.77, c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d expected;
  expected << c + n[0] * n[0] * (1 - c), n[0] * n[1] * (1 - c) - n[2] * s, n[0] * n[2] * (1 - c) + n[1] * s,
      n[1] * n[0] * (1 - c) + n[2] * s, c + n[1] * n[1] * (1 - c), n[1] * n[2] * (1 - c) - n[0] * s,
      n[2] * n[0] * (1 - c) - n[1] * s, n[2] * n[1] * (1 - c) + n[0] * s, c + n[2] * n[2] * (1 - c);
  const Eigen::Matrix3d r = rodrigues_rotation(n, a);
  EXPECT_LT((r - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
}

TEST(RigidTransform, ComposeAndInverseIdentities) {
  const RigidTransform a = general_transform(0.9, {0.3, -1.2, 2.0}, {1, 2, 3}, {4.0, -0.5, 1.5});
  const RigidTransform b = general_transform(-2.1, {-1.0, 0.4, 0.2}, {-0.2, 1, 0.1}, {-3.0, 2.0, 0.25});
  const Vec3 x{0.7, -2.3, 1.1};
  // (a * b)(x) = a(b(x)).
  expect_near((a * b).apply(x), a.apply(b.apply(x)), 1e-14);
  // a^-1 a = a a^-1 = identity.
  for (const RigidTransform& t : {a.inverse() * a, a * a.inverse()}) {
    EXPECT_LT((t.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT(t.translation.cwiseAbs().maxCoeff(), 1e-14);
  }
  // (a b)^-1 = b^-1 a^-1.
  const RigidTransform lhs = (a * b).inverse(), rhs = b.inverse() * a.inverse();
  EXPECT_LT((lhs.rotation - rhs.rotation).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((lhs.translation - rhs.translation).cwiseAbs().maxCoeff(), 1e-14);
  // Point sets, including in place.
  std::vector<Vec3> points{x, {1, 2, 3}, {-4, 0, 0.5}};
  const std::vector<Vec3> moved = a.apply(points);
  a.apply(points, points);
  for (std::size_t i = 0; i < points.size(); ++i) expect_near(points[i], moved[i], 0.0);
  expect_near(a.inverse().apply(moved[0]), x, 1e-14);
  std::vector<Vec3> wrong(2);
  EXPECT_THROW(a.apply(moved, wrong), std::invalid_argument);
}

TEST(RigidTransform, ZeroAxisIsRejected) {
  EXPECT_THROW(RigidTransform::rotation_about_axis({0, 0, 0}, {0, 0, 0}, 1.0), std::invalid_argument);
}

TEST(RigidVelocity, MatchesFiniteDifferencesOfAMovingTransform) {
  // x(t) = shift(t) + Rot(origin, d, omega t) x_body: velocity v0 + omega d x (x - origin), v0 = shift'.
  const Vec3 origin{0.4, -0.3, 1.0}, d{0.2, 0.9, -0.4};
  const double omega = 2.5, t = 0.37;
  const Vec3 shift_rate{1.5, -0.7, 0.2};
  const auto at = [&](double time) {
    return RigidTransform::from_translation({shift_rate[0] * time, shift_rate[1] * time, shift_rate[2] * time}) *
           RigidTransform::rotation_about_axis(origin, d, omega * time);
  };
  const Vec3 body{1.3, 0.8, -2.0};
  const double h = 1e-6;
  const Vec3 xp = at(t + h).apply(body), xm = at(t - h).apply(body), x = at(t).apply(body);
  const Vec3 fd{(xp[0] - xm[0]) / (2 * h), (xp[1] - xm[1]) / (2 * h), (xp[2] - xm[2]) / (2 * h)};
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const Vec3 w{omega * d[0] / n, omega * d[1] / n, omega * d[2] / n};
  // The axis point moves with the shift only: its velocity is shift_rate; reference point = its position.
  const Vec3 axis_now = at(t).apply(origin);
  const RigidVelocity v{axis_now, shift_rate, w};
  expect_near(v.at(x), fd, 1e-8);
  expect_near(rigid_body_velocity(shift_rate, w, axis_now, x), fd, 1e-8);
}

}  // namespace
}  // namespace wingrock::fullorder
