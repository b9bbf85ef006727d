#include "wingrock/fullorder/motion_tree.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <Eigen/LU>

#include "wingrock/datasets/edit_distance.hpp"

namespace wingrock::fullorder {
namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// " (did you mean 'x'?)" for the closest name within a small edit distance, else the list of names.
std::string suggestion(const std::string& name, const std::vector<MotionNodeSpec>& specs) {
  std::size_t best = std::string::npos;
  std::string closest;
  for (const MotionNodeSpec& spec : specs) {
    const std::size_t d = datasets::edit_distance(name, spec.name);
    if (d < best) {
      best = d;
      closest = spec.name;
    }
  }
  if (!closest.empty() && (best <= 2 || best <= closest.size() / 3)) return " (did you mean '" + closest + "'?)";
  std::string list;
  for (const MotionNodeSpec& spec : specs) list += (list.empty() ? "" : ", ") + spec.name;
  return list.empty() ? " (there are no motion nodes)" : " (motion nodes: " + list + ")";
}

bool finite(double v) { return std::isfinite(v); }

void validate_law(const MotionNodeSpec& spec) {
  const MotionLaw& law = spec.law;
  const std::string& key = spec.key;
  const auto fail = [&](const std::string& option, const std::string& what) {
    throw MotionError(key + "." + option + ": " + what);
  };
  if (!finite(law.theta0)) fail("theta0", "must be finite (got " + number(law.theta0) + ")");
  if (!finite(law.rate)) fail("rate", "must be finite (got " + number(law.rate) + ")");
  switch (law.kind) {
    case MotionLawKind::fixed:
    case MotionLawKind::constant_rate:
      break;
    case MotionLawKind::fourier:
      if (!(law.frequency > 0.0) || !finite(law.frequency))
        fail("frequency", "fourier needs frequency > 0 Hz (got " + number(law.frequency) + ")");
      for (double c : law.cos_coefficients)
        if (!finite(c)) fail("cos_coefficients", "must be finite");
      for (double c : law.sin_coefficients)
        if (!finite(c)) fail("sin_coefficients", "must be finite");
      if (!finite(law.a0)) fail("a0", "must be finite");
      break;
    case MotionLawKind::polynomial:
      if (law.polynomial.empty()) fail("polynomial", "needs at least one coefficient (c_0)");
      for (double c : law.polynomial)
        if (!finite(c)) fail("polynomial", "coefficients must be finite");
      if (std::isnan(law.hold_after) || law.hold_after < 0.0)
        fail("hold_after", "must be >= 0 s (got " + number(law.hold_after) + ")");
      break;
    case MotionLawKind::ramp:
      if (!finite(law.theta_end)) fail("theta_end", "must be finite (got " + number(law.theta_end) + ")");
      if (law.rate == 0.0 || (law.theta_end - law.theta0) * law.rate < 0.0)
        fail("rate", "a ramp from theta0 = " + number(law.theta0) + " to theta_end = " + number(law.theta_end) +
                         " rad needs a non-zero rate of the sign of theta_end - theta0 (got " + number(law.rate) +
                         " rad/s)");
      break;
    case MotionLawKind::free_roll: {
      if (const std::string error = law.free_roll.validate(key); !error.empty()) throw MotionError(error);
      if (law.theta0 < law.free_roll.angle_min || law.theta0 > law.free_roll.angle_max)
        fail("theta0", "initial angle " + number(law.theta0) + " rad lies outside the limits [" +
                           number(law.free_roll.angle_min) + ", " + number(law.free_roll.angle_max) + "] rad");
      break;
    }
  }
}

}  // namespace

const char* to_string(MotionLawKind kind) {
  switch (kind) {
    case MotionLawKind::fixed: return "fixed";
    case MotionLawKind::fourier: return "fourier";
    case MotionLawKind::polynomial: return "polynomial";
    case MotionLawKind::constant_rate: return "constant_rate";
    case MotionLawKind::ramp: return "ramp";
    case MotionLawKind::free_roll: return "free_roll";
  }
  return "?";
}

MotionLawKind motion_law_kind_from_string(const std::string& name, const std::string& key) {
  for (MotionLawKind kind : {MotionLawKind::fixed, MotionLawKind::fourier, MotionLawKind::polynomial,
                             MotionLawKind::constant_rate, MotionLawKind::ramp, MotionLawKind::free_roll})
    if (name == to_string(kind)) return kind;
  throw MotionError(key + ": unknown motion law '" + name +
                    "' (expected fixed, fourier, polynomial, constant_rate, ramp or free_roll)");
}

MotionTree::MotionTree(std::vector<MotionNodeSpec> specs) : specs_(std::move(specs)) {
  const std::size_t n = specs_.size();
  for (MotionNodeSpec& spec : specs_)
    if (spec.key.empty()) spec.key = spec.name.empty() ? std::string("motion") : spec.name;
  for (std::size_t i = 0; i < n; ++i) {
    const MotionNodeSpec& spec = specs_[i];
    if (spec.name.empty()) throw MotionError(spec.key + ": a motion node needs a non-empty name");
    for (std::size_t j = 0; j < i; ++j)
      if (specs_[j].name == spec.name)
        throw MotionError(spec.key + ": motion node name '" + spec.name + "' is already used by " + specs_[j].key);
  }
  parents_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const MotionNodeSpec& spec = specs_[i];
    if (spec.parent.empty()) continue;
    const auto it = std::find_if(specs_.begin(), specs_.end(), [&](const MotionNodeSpec& s) { return s.name == spec.parent; });
    if (it == specs_.end())
      throw MotionError(spec.key + ": parent '" + spec.parent + "' is not a motion node" + suggestion(spec.parent, specs_));
    parents_[i] = static_cast<long>(it - specs_.begin());
  }
  // Loops: follow the parents from every node; a chain longer than n revisits a node.
  std::vector<std::size_t> depth(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::size_t> chain{i};
    long p = parents_[i];
    while (p >= 0) {
      const auto node = static_cast<std::size_t>(p);
      const auto seen = std::find(chain.begin(), chain.end(), node);
      if (seen != chain.end()) {
        // The chain runs child -> parent; report the loop from the node that closes it, in that direction.
        std::string path;
        for (auto it = seen; it != chain.end(); ++it) path += specs_[*it].key + " -> ";
        path += specs_[node].key;
        throw MotionError(path + ": the motion tree has a loop");
      }
      chain.push_back(node);
      p = parents_[node];
    }
    depth[i] = chain.size() - 1;
  }
  for (const MotionNodeSpec& spec : specs_) {
    const Vec3& d = spec.axis_direction;
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(length > 0.0) || !std::isfinite(length))
      throw MotionError(spec.key + ".axis_direction: the rotation axis needs a direction of non-zero, finite length (got (" +
                        number(d[0]) + ", " + number(d[1]) + ", " + number(d[2]) + "))");
    for (double o : spec.axis_origin)
      if (!std::isfinite(o)) throw MotionError(spec.key + ".axis_origin: must be finite");
    const Eigen::Matrix3d& r = spec.pose.rotation;
    const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(orthogonality <= 1e-10) || !(r.determinant() > 0.0) || !spec.pose.translation.allFinite())
      throw MotionError(spec.key + ".pose: the static pose must be a proper rigid transform (orthonormal rotation "
                        "with det +1, finite translation; |R^T R - I| = " + number(orthogonality) + ")");
    validate_law(spec);
  }
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[i] = i;
  std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
  free_state_.assign(n, AngleState{});
  for (std::size_t i = 0; i < n; ++i)
    if (specs_[i].law.kind == MotionLawKind::free_roll) free_state_[i] = {specs_[i].law.theta0, specs_[i].law.rate, 0.0};
}

std::size_t MotionTree::index(const std::string& name) const {
  for (std::size_t i = 0; i < specs_.size(); ++i)
    if (specs_[i].name == name) return i;
  throw MotionError("motion node '" + name + "' not found" + suggestion(name, specs_));
}

std::vector<std::size_t> MotionTree::subtree(std::size_t node) const {
  std::vector<std::size_t> nodes;
  for (std::size_t i : order_) {
    for (long p = static_cast<long>(i); p >= 0; p = parents_[static_cast<std::size_t>(p)])
      if (static_cast<std::size_t>(p) == node) {
        nodes.push_back(i);
        break;
      }
  }
  return nodes;
}

AngleState MotionTree::angle(std::size_t node, double t) const {
  const MotionLaw& law = specs_.at(node).law;
  switch (law.kind) {
    case MotionLawKind::fixed: return {law.theta0, 0.0, 0.0};
    case MotionLawKind::constant_rate: return {law.theta0 + law.rate * t, law.rate, 0.0};
    case MotionLawKind::fourier: {
      AngleState s{law.a0, 0.0, 0.0};
      const double w = 2.0 * std::numbers::pi * law.frequency;
      const std::size_t terms = std::max(law.cos_coefficients.size(), law.sin_coefficients.size());
      for (std::size_t k = 1; k <= terms; ++k) {
        const double a = k <= law.cos_coefficients.size() ? law.cos_coefficients[k - 1] : 0.0;
        const double b = k <= law.sin_coefficients.size() ? law.sin_coefficients[k - 1] : 0.0;
        const double wk = w * double(k);
        const double c = std::cos(wk * t), sn = std::sin(wk * t);
        s.theta += a * c + b * sn;
        s.rate += wk * (-a * sn + b * c);
        s.accel -= wk * wk * (a * c + b * sn);
      }
      return s;
    }
    case MotionLawKind::polynomial: {
      const bool held = t > law.hold_after;
      const double te = held ? law.hold_after : t;
      AngleState s{0.0, 0.0, 0.0};
      for (std::size_t k = law.polynomial.size(); k-- > 0;) {  // Horner for p, p', p''
        s.accel = s.accel * te + 2.0 * s.rate;
        s.rate = s.rate * te + s.theta;
        s.theta = s.theta * te + law.polynomial[k];
      }
      if (held) s.rate = s.accel = 0.0;
      return s;
    }
    case MotionLawKind::ramp: {
      const double t_end = (law.theta_end - law.theta0) / law.rate;
      if (t < t_end) return {law.theta0 + law.rate * t, law.rate, 0.0};
      return {law.theta_end, 0.0, 0.0};
    }
    case MotionLawKind::free_roll: return free_state_[node];
  }
  return {};
}

RigidTransform MotionTree::local_transform(std::size_t node, double t) const {
  const MotionNodeSpec& spec = specs_.at(node);
  return RigidTransform::rotation_about_axis(spec.axis_origin, spec.axis_direction, angle(node, t).theta) * spec.pose;
}

RigidTransform MotionTree::transform(std::size_t node, double t) const {
  RigidTransform result = local_transform(node, t);
  for (long p = parents_.at(node); p >= 0; p = parents_[static_cast<std::size_t>(p)])
    result = local_transform(static_cast<std::size_t>(p), t) * result;
  return result;
}

std::vector<RigidTransform> MotionTree::transforms(double t) const {
  std::vector<RigidTransform> result(specs_.size());
  for (std::size_t i : order_) {
    const long p = parents_[i];
    result[i] = p < 0 ? local_transform(i, t) : result[static_cast<std::size_t>(p)] * local_transform(i, t);
  }
  return result;
}

AxisLine MotionTree::axis(std::size_t node, double t) const {
  const MotionNodeSpec& spec = specs_.at(node);
  const long p = parents_[node];
  const RigidTransform parent = p < 0 ? RigidTransform::identity() : transform(static_cast<std::size_t>(p), t);
  Vec3 d = parent.apply_vector(spec.axis_direction);
  const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (double& c : d) c /= length;
  return {parent.apply(spec.axis_origin), d};
}

RigidVelocity MotionTree::velocity(std::size_t node, double t) const {
  const long p = parents_.at(node);
  const AxisLine line = axis(node, t);
  const double rate = angle(node, t).rate;
  RigidVelocity v;
  v.origin = line.origin;
  if (p >= 0) {
    const RigidVelocity parent = velocity(static_cast<std::size_t>(p), t);
    v.origin_velocity = parent.at(line.origin);  // the axis origin is carried by the parent
    v.angular_velocity = parent.angular_velocity;
  }
  for (int c = 0; c < 3; ++c) v.angular_velocity[c] += rate * line.direction[c];
  return v;
}

std::vector<std::size_t> MotionTree::free_dofs() const {
  std::vector<std::size_t> nodes;
  for (std::size_t i = 0; i < specs_.size(); ++i)
    if (specs_[i].law.kind == MotionLawKind::free_roll) nodes.push_back(i);
  return nodes;
}

FreeRollInitial MotionTree::free_initial(std::size_t node) const {
  const MotionNodeSpec& spec = specs_.at(node);
  if (spec.law.kind != MotionLawKind::free_roll)
    throw MotionError(spec.key + ": not a free_roll node (law " + to_string(spec.law.kind) + ")");
  return {0.0, spec.law.theta0, spec.law.rate, 0.0};
}

void MotionTree::set_free_state(std::size_t node, const AngleState& state) {
  const MotionNodeSpec& spec = specs_.at(node);
  if (spec.law.kind != MotionLawKind::free_roll)
    throw MotionError(spec.key + ": set_free_state on a node whose law is " + to_string(spec.law.kind) +
                      ", not free_roll");
  free_state_[node] = state;
}

}  // namespace wingrock::fullorder
