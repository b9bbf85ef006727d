#include "wingrock/fullorder/rigid_transform.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace wingrock::fullorder {
namespace {

Eigen::Vector3d to_eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }
Vec3 to_vec3(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

}  // namespace

Eigen::Matrix3d rodrigues_rotation(const Eigen::Vector3d& unit_axis, double angle) {
  assert(std::abs(unit_axis.norm() - 1.0) < 1e-12);
  Eigen::Matrix3d k;
  k << 0.0, -unit_axis[2], unit_axis[1],  //
      unit_axis[2], 0.0, -unit_axis[0],   //
      -unit_axis[1], unit_axis[0], 0.0;
  return Eigen::Matrix3d::Identity() + std::sin(angle) * k + (1.0 - std::cos(angle)) * (k * k);
}

RigidTransform RigidTransform::from_translation(const Vec3& t) {
  RigidTransform result;
  result.translation = to_eigen(t);
  return result;
}

RigidTransform RigidTransform::rotation_about_axis(const Vec3& origin, const Vec3& direction, double angle) {
  const Eigen::Vector3d d = to_eigen(direction);
  const double length = d.norm();
  if (!(length > 0.0) || !std::isfinite(length))
    throw std::invalid_argument("rotation axis direction (" + std::to_string(direction[0]) + ", " +
                                std::to_string(direction[1]) + ", " + std::to_string(direction[2]) +
                                ") has zero or non-finite length");
  RigidTransform result;
  result.rotation = rodrigues_rotation(d / length, angle);
  const Eigen::Vector3d o = to_eigen(origin);
  result.translation = o - result.rotation * o;  // x' = o + R (x - o)
  return result;
}

Vec3 RigidTransform::apply(const Vec3& x) const { return to_vec3(rotation * to_eigen(x) + translation); }

Vec3 RigidTransform::apply_vector(const Vec3& v) const { return to_vec3(rotation * to_eigen(v)); }

std::vector<Vec3> RigidTransform::apply(std::span<const Vec3> points) const {
  std::vector<Vec3> out(points.size());
  apply(points, out);
  return out;
}

void RigidTransform::apply(std::span<const Vec3> points, std::span<Vec3> out) const {
  if (out.size() != points.size())
    throw std::invalid_argument("RigidTransform::apply: " + std::to_string(points.size()) + " points but " +
                                std::to_string(out.size()) + " outputs");
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = apply(points[i]);  // element-wise: aliasing is safe
}

RigidTransform RigidTransform::inverse() const {
  RigidTransform result;
  result.rotation = rotation.transpose();
  result.translation = -(result.rotation * translation);
  return result;
}

RigidTransform operator*(const RigidTransform& a, const RigidTransform& b) {
  RigidTransform result;
  result.rotation = a.rotation * b.rotation;
  result.translation = a.rotation * b.translation + a.translation;
  return result;
}

Vec3 RigidVelocity::at(const Vec3& x) const { return rigid_body_velocity(origin_velocity, angular_velocity, origin, x); }

Vec3 rigid_body_velocity(const Vec3& v0, const Vec3& omega, const Vec3& x0, const Vec3& x) {
  const Eigen::Vector3d v = to_eigen(v0) + to_eigen(omega).cross(to_eigen(x) - to_eigen(x0));
  return to_vec3(v);
}

}  // namespace wingrock::fullorder
