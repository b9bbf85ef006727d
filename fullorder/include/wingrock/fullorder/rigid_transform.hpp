#pragma once
// RigidTransform: a proper rigid motion x' = R x + t of 3-D points (R orthonormal, det R = +1; t in m), the
// building block of the motion tree (motion_tree.hpp) that places every component mesh in the background
// frame. Composition follows function composition: (a * b)(x) = a(b(x)), so a node's transform to the
// background is parent_to_background * node_to_parent. RigidVelocity is the velocity field of a rigid body,
// v(x) = v0 + omega x (x - x0) (m/s, rad/s), used for grid and wall velocities.
//
// Points cross the interface as Vec3 (mesh.hpp); the rotation is kept as an Eigen matrix.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

// The rotation matrix of a right-handed rotation by `angle` (rad) about the unit vector `unit_axis`
// (Rodrigues: R = I + sin(a) K + (1 - cos(a)) K^2, K the cross-product matrix of the axis). The axis must
// already be unit length (debug-asserted).
Eigen::Matrix3d rodrigues_rotation(const Eigen::Vector3d& unit_axis, double angle);

struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // m

  static RigidTransform identity() { return {}; }
  static RigidTransform from_translation(const Vec3& t);
  // Rotation by `angle` (rad, right-handed) about the line through `origin` (m) along `direction` (any
  // length > 0; normalized here). Points on the line are fixed. Throws std::invalid_argument when the
  // direction has zero (or non-finite) length.
  static RigidTransform rotation_about_axis(const Vec3& origin, const Vec3& direction, double angle);

  Vec3 apply(const Vec3& x) const;              // R x + t
  Vec3 apply_vector(const Vec3& v) const;       // R v (directions, velocities, area vectors)
  std::vector<Vec3> apply(std::span<const Vec3> points) const;
  // Writes R x + t of every point of `points` into `out` (same size; may alias `points`).
  void apply(std::span<const Vec3> points, std::span<Vec3> out) const;

  RigidTransform inverse() const;  // R^T (x - t)
};

// (a * b)(x) = a(b(x)): apply b first.
RigidTransform operator*(const RigidTransform& a, const RigidTransform& b);

// Velocity field of a rigid body in one frame: v(x) = origin_velocity + angular_velocity x (x - origin).
struct RigidVelocity {
  Vec3 origin{0.0, 0.0, 0.0};            // m, the reference point x0
  Vec3 origin_velocity{0.0, 0.0, 0.0};   // m/s, velocity of the body point at x0
  Vec3 angular_velocity{0.0, 0.0, 0.0};  // rad/s

  Vec3 at(const Vec3& x) const;
};

Vec3 rigid_body_velocity(const Vec3& v0, const Vec3& omega, const Vec3& x0, const Vec3& x);

}  // namespace wingrock::fullorder
