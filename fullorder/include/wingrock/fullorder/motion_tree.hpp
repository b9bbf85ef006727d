#pragma once
// MotionTree: the hierarchy of rigid motions that places every component mesh (background -> wing -> flap,
// as TAU's motion module in seeds 000/001). Each node moves relative to its parent (an empty parent name =
// the fixed background / inertial frame) by
//   node_to_parent(t) = Rot(axis_origin, axis_direction, theta(t)) * pose,
// i.e. the static pose first places the node's own coordinates in the parent frame (e.g. the sting's
// incidence), then the rotation by theta(t) about the node's axis (origin and direction in the PARENT frame;
// the rig's roll axis is the body x axis, positive right wing down) moves it. Composed to the background:
//   node_to_background(t) = parent_to_background(t) * node_to_parent(t).
//
// Motion laws for theta(t) (rad, t in s):
//   fixed          theta = theta0
//   fourier        theta = a0 + sum_k a_k cos(2 pi k f t) + b_k sin(2 pi k f t)   (forced oscillation)
//   polynomial     theta = sum_k c_k t^k for t <= hold_after, then held at its value there (seed 000's flap)
//   constant_rate  theta = theta0 + rate t (about the free-stream direction: conical rotation, rotary balance)
//   ramp           theta = theta0 + rate t until theta_end is reached, then held (quasi-static sweeps,
//                  seed 002: 0.5 deg/s)
//   free_roll      theta, rate, accel from the rigid-body state (free_roll.hpp), set by the coupled solver
//                  through set_free_state(); initially theta0 and rate.
//
// The moment driving a free node is the rolling moment about its axis in the background frame (axis())
// of the walls of the node and of all its descendants (subtree()): a flap rolls with its wing.
//
// Specs carry the key they were read from (e.g. "motion.flap_left"); every validation error names it:
//   "motion.flap: parent 'wingg' is not a motion node (did you mean 'wing'?)",
//   "motion.wing -> motion.flap -> motion.wing: the motion tree has a loop",
//   "motion.wing.inertia: free_roll needs inertia > 0 kg m^2 (got 0)", ...

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "wingrock/fullorder/free_roll.hpp"
#include "wingrock/fullorder/rigid_transform.hpp"

namespace wingrock::fullorder {

class MotionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MotionLawKind { fixed, fourier, polynomial, constant_rate, ramp, free_roll };
const char* to_string(MotionLawKind kind);
// Throws MotionError naming `key` and the valid names for an unknown name.
MotionLawKind motion_law_kind_from_string(const std::string& name, const std::string& key);

struct MotionLaw {
  MotionLawKind kind = MotionLawKind::fixed;
  double theta0 = 0.0;     // rad: fixed value; start of constant_rate / ramp; free_roll initial angle
  double rate = 0.0;       // rad/s: constant_rate, ramp (signed, towards theta_end); free_roll initial rate
  double theta_end = 0.0;  // rad: ramp end (reached in the direction of rate)
  double frequency = 0.0;  // Hz, fourier (> 0)
  double a0 = 0.0;         // rad, fourier mean
  std::vector<double> cos_coefficients;  // rad, a_1 ... a_K
  std::vector<double> sin_coefficients;  // rad, b_1 ... b_K
  std::vector<double> polynomial;        // c_0 ... c_N in rad/s^k
  double hold_after = std::numeric_limits<double>::infinity();  // s, polynomial held after this time
  FreeRollOptions free_roll;             // free_roll only
};

struct MotionNodeSpec {
  std::string name;
  std::string parent;                  // empty = the background frame
  std::string key;                     // where the spec was read, for errors ("motion.wing"); default: name
  RigidTransform pose;                 // static offset, node coordinates -> parent frame
  Vec3 axis_origin{0.0, 0.0, 0.0};     // m, parent frame
  Vec3 axis_direction{1.0, 0.0, 0.0};  // parent frame, any length > 0
  MotionLaw law;
};

// The axis of a node in the background frame at one time.
struct AxisLine {
  Vec3 origin{0.0, 0.0, 0.0};     // m
  Vec3 direction{1.0, 0.0, 0.0};  // unit
};

class MotionTree {
 public:
  MotionTree() = default;
  // Validates all specs (names unique and non-empty, parents exist, no loop, axis length > 0, law
  // parameters, free_roll options) and throws MotionError naming the key on the first violation.
  explicit MotionTree(std::vector<MotionNodeSpec> specs);

  std::size_t size() const { return specs_.size(); }
  const MotionNodeSpec& spec(std::size_t node) const { return specs_.at(node); }
  // Index of a node by name; throws MotionError with a did-you-mean suggestion when absent.
  std::size_t index(const std::string& name) const;
  // -1 for a child of the background.
  long parent(std::size_t node) const { return parents_.at(node); }
  // Nodes ordered so that every parent precedes its children.
  const std::vector<std::size_t>& order() const { return order_; }
  // The node and all its descendants (parents first).
  std::vector<std::size_t> subtree(std::size_t node) const;

  // theta, rate, accel of the node's own law at time t (free nodes: the state last set).
  AngleState angle(std::size_t node, double t) const;
  // node coordinates -> parent frame, and -> background.
  RigidTransform local_transform(std::size_t node, double t) const;
  RigidTransform transform(std::size_t node, double t) const;
  std::vector<RigidTransform> transforms(double t) const;  // one per node, to the background
  // The node's rigid velocity field in the background frame (grid and wall velocities):
  // omega = omega_parent + theta' R_parent d, reference point = the node's axis origin in the background.
  RigidVelocity velocity(std::size_t node, double t) const;
  AxisLine axis(std::size_t node, double t) const;

  // Nodes with a free_roll law, in index order.
  std::vector<std::size_t> free_dofs() const;
  // The initial state of a free node for FreeRoll (time 0, theta0, rate).
  FreeRollInitial free_initial(std::size_t node) const;
  // Sets the state of a free node (throws MotionError if the node is not free).
  void set_free_state(std::size_t node, const AngleState& state);

 private:
  std::vector<MotionNodeSpec> specs_;
  std::vector<long> parents_;
  std::vector<std::size_t> order_;
  std::vector<AngleState> free_state_;
};

}  // namespace wingrock::fullorder
