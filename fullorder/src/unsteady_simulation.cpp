#include "wingrock/fullorder/unsteady_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wingrock/datasets/result_writer.hpp"
#include "wingrock/fullorder/checkpoint.hpp"
#include "vec3_ops.hpp"

namespace wingrock::fullorder {

namespace {

using vec3::dot;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool is_wall(BoundaryKind kind) { return kind == BoundaryKind::slip_wall || kind == BoundaryKind::no_slip_wall; }


Vec3 rotate_back(const RigidTransform& t, const Vec3& v) {  // R^T v
  const Eigen::Vector3d r = t.rotation.transpose() * Eigen::Vector3d(v[0], v[1], v[2]);
  return {r[0], r[1], r[2]};
}

}  // namespace

std::string UnsteadyOptions::validate() const {
  if (const std::string p = dual_time.validate(); !p.empty()) return p;
  if (steps < 1) return "steps: expected >= 1, got " + std::to_string(steps);
  if (const std::string p = overset.validate(); !p.empty()) return "overset: " + p;
  if (const std::string p = reference.validate(); !p.empty()) return "reference: " + p;
  return {};
}

UnsteadySimulation::UnsteadySimulation(std::vector<UnsteadyComponent> components, std::vector<PatchBoundary> boundaries,
                                       MotionTree motion, const Gas& gas, const FlowVector& free_stream_primitive,
                                       const SpatialOptions& spatial, const UnsteadyOptions& options)
    : options_(options), gas_(gas), motion_(std::move(motion)) {
  if (const std::string p = options_.validate(); !p.empty()) throw std::invalid_argument("unsteady options: " + p);
  if (components.empty()) throw std::invalid_argument("unsteady simulation: no component mesh");

  // Components and their motion nodes.
  std::vector<ComponentMesh> meshes;
  for (auto& c : components) {
    long node = -1;
    if (!c.motion_node.empty()) {
      try {
        node = static_cast<long>(motion_.index(c.motion_node));
      } catch (const MotionError& e) {
        throw std::invalid_argument("component '" + c.name + "': motion node '" + c.motion_node + "': " + e.what());
      }
    }
    component_nodes_.push_back(c.motion_node);
    component_node_index_.push_back(node);
    meshes.push_back({c.name, std::move(c.mesh)});
  }
  composite_ = std::make_unique<CompositeMesh>(std::move(meshes));
  flow_mesh_ = std::make_unique<Mesh>(composite_->mesh());

  // One boundary condition per composite patch, in patch order.
  const auto& patches = flow_mesh_->patches();
  for (const auto& b : boundaries) {
    bool found = false;
    for (const auto& p : patches) found = found || p.name == b.patch;
    if (!found) throw std::invalid_argument("boundary condition for '" + b.patch + "': the composite mesh has no such patch");
  }
  for (const auto& p : patches) {
    const auto it = std::find_if(boundaries.begin(), boundaries.end(), [&](const PatchBoundary& b) { return b.patch == p.name; });
    if (it == boundaries.end()) throw std::invalid_argument("patch '" + p.name + "' of the composite mesh has no boundary condition");
    boundaries_.push_back(*it);
  }
  for (std::size_t i = 0; i < boundaries_.size(); ++i)
    if (is_wall(boundaries_[i].kind)) walls_.push_back(i);

  residual_ = std::make_unique<FlowResidual>(*flow_mesh_, gas_, free_stream_primitive, boundaries_, spatial);
  if (!options_.turbulence_model.empty())
    turbulence_ = make_turbulence_model(options_.turbulence_model, *residual_, options_.turbulence);
  if (composite_->num_components() > 1)
    assembly_ = std::make_unique<OversetAssembly>(*composite_, boundaries_, options_.overset);

  // Free nodes, the walls that drive each (its subtree's components), the recorded node.
  for (const std::size_t node : motion_.free_dofs()) {
    const MotionNodeSpec& spec = motion_.spec(node);
    try {
      free_rolls_.push_back(std::make_unique<FreeRoll>(spec.law.free_roll, motion_.free_initial(node), spec.key));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(e.what());
    }
    free_nodes_.push_back(node);
    const std::vector<std::size_t> subtree = motion_.subtree(node);
    std::vector<std::size_t> walls;
    for (const std::size_t w : walls_) {
      const std::size_t component = [&] {
        for (std::size_t k = 0; k < composite_->num_components(); ++k) {
          const MeshComponent& mc = composite_->components()[k];
          if (w >= mc.first_patch && w < mc.first_patch + mc.num_patches) return k;
        }
        return std::size_t{0};
      }();
      const long cn = component_node_index_[component];
      if (cn >= 0 && std::find(subtree.begin(), subtree.end(), static_cast<std::size_t>(cn)) != subtree.end())
        walls.push_back(w);
    }
    free_walls_.push_back(std::move(walls));
    motion_.set_free_state(node, free_rolls_.back()->committed());
  }
  if (!options_.record_node.empty()) {
    try {
      record_node_ = static_cast<long>(motion_.index(options_.record_node));
    } catch (const MotionError& e) {
      throw std::invalid_argument(std::string("record_node: ") + e.what());
    }
  } else if (!free_nodes_.empty()) {
    record_node_ = static_cast<long>(free_nodes_.front());
  } else {
    for (const long n : component_node_index_)
      if (n >= 0) {
        record_node_ = n;
        break;
      }
  }

  u_.assign(static_cast<std::size_t>(flow_mesh_->num_cells()), conservative_from_primitive(free_stream_primitive, gas_.gamma));
  r_.resize(u_.size());

  // Node positions of the flow mesh at time t: each component's reference nodes placed by its node.
  auto positions = [this](double t) {
    const std::vector<RigidTransform> placements = component_placements(t);
    const auto reference = composite_->reference_mesh().nodes();
    std::vector<Vec3> nodes(reference.size());
    for (std::size_t k = 0; k < composite_->num_components(); ++k) {
      const MeshComponent& mc = composite_->components()[k];
      const auto first = static_cast<std::size_t>(mc.first_node), count = static_cast<std::size_t>(mc.num_nodes);
      placements[k].apply(reference.subspan(first, count), std::span<Vec3>(nodes).subspan(first, count));
    }
    return nodes;
  };
  dual_ = std::make_unique<DualTimeSolver>(*flow_mesh_, *residual_, positions, options_.dual_time, 0.0);
  if (turbulence_) dual_->set_turbulence(turbulence_.get());
  if (assembly_) {
    dual_->set_after_motion([this](TimeLevels& levels) {
      composite_->place_components(component_placements(levels.time));
      const auto t0 = std::chrono::steady_clock::now();
      assembly_->assemble();
      assembly_seconds_ += seconds_since(t0);
      assembly_->initialise_revived(levels.u);
      if (!levels.previous.empty()) assembly_->initialise_revived(levels.previous);
      dual_->set_constraint(assembly_->constraint());
    });
    composite_->place_components(component_placements(0.0));
    assembly_->assemble();
    dual_->set_constraint(assembly_->constraint());
    assembly_->interpolate(u_);
  }
  evaluate_at_solution();
}

UnsteadySimulation::~UnsteadySimulation() = default;

std::vector<RigidTransform> UnsteadySimulation::component_placements(double t) const {
  const std::vector<RigidTransform> nodes = motion_.transforms(t);
  std::vector<RigidTransform> out;
  for (const long n : component_node_index_) out.push_back(n >= 0 ? nodes[static_cast<std::size_t>(n)] : RigidTransform{});
  return out;
}

int UnsteadySimulation::steps_done() const { return dual_->state().step; }
double UnsteadySimulation::time() const { return dual_->time(); }

const FreeRoll* UnsteadySimulation::free_roll(std::size_t node) const {
  for (std::size_t k = 0; k < free_nodes_.size(); ++k)
    if (free_nodes_[k] == node) return free_rolls_[k].get();
  return nullptr;
}

void UnsteadySimulation::evaluate_at_solution() { residual_->evaluate(u_, r_); }

ForceReport UnsteadySimulation::forces() const {
  ForceReference ref = options_.reference;
  if (record_node_ >= 0) ref.moment_center = motion_.axis(static_cast<std::size_t>(record_node_), time()).origin;
  else ref.moment_center = {0.0, 0.0, 0.0};
  const std::span<const double> eddy = turbulence_ ? turbulence_->eddy_viscosity() : std::span<const double>{};
  ForceReport f = integrate_forces(*residual_, walls_, ref, eddy);
  if (record_node_ >= 0) {  // body axes of the recorded node: rotate back from the background frame
    const RigidTransform t = motion_.transform(static_cast<std::size_t>(record_node_), time());
    f.force_body = mesh_to_body(rotate_back(t, f.force));
    f.moment_body = mesh_to_body(rotate_back(t, f.moment));
    const double qs = f.q * ref.area;
    f.CX = f.force_body[0] / qs;
    f.CYb = f.force_body[1] / qs;
    f.CZ = f.force_body[2] / qs;
    f.Cl = f.moment_body[0] / (qs * ref.span);
    f.Cm = f.moment_body[1] / (qs * ref.chord);
    f.Cn = f.moment_body[2] / (qs * ref.span);
  }
  return f;
}

double UnsteadySimulation::free_moment(std::size_t k) const {
  const std::size_t node = free_nodes_[k];
  if (free_walls_[k].empty()) return 0.0;
  const AxisLine axis = motion_.axis(node, time());
  ForceReference ref = options_.reference;
  ref.moment_center = axis.origin;
  const std::span<const double> eddy = turbulence_ ? turbulence_->eddy_viscosity() : std::span<const double>{};
  const ForceReport f = integrate_forces(*residual_, free_walls_[k], ref, eddy);
  return dot(f.moment, axis.direction);
}

StepRecord UnsteadySimulation::step(const std::function<bool(const IterationReport&)>& inner_progress) {
  const auto t0 = std::chrono::steady_clock::now();
  assembly_seconds_ = 0.0;
  const double dt = options_.dual_time.time_step;
  std::vector<std::vector<double>> rolls_before;  // committed free-roll states, to undo a failed step
  for (const auto& roll : free_rolls_) rolls_before.push_back(roll->state());
  for (std::size_t k = 0; k < free_nodes_.size(); ++k) {
    free_rolls_[k]->predict(dt);
    motion_.set_free_state(free_nodes_[k], free_rolls_[k]->guess());
  }
  // The levels at t^n, to re-run the flow step (strong coupling) or to stay at t^n after a failure.
  const UnsteadySimulationState saved = state();
  auto back_to_saved = [&] {
    dual_->resume(saved.dual_time);
    u_ = saved.u;
    if (turbulence_) std::copy(saved.turbulence.begin(), saved.turbulence.end(), turbulence_->state().begin());
  };

  DualTimeStepReport report;
  int inner_iterations = 0, solves = 0;
  double change = 0.0;
  for (;;) {
    try {
      report = dual_->step(u_, inner_progress);
    } catch (...) {
      back_to_saved();
      for (std::size_t k = 0; k < free_nodes_.size(); ++k) free_rolls_[k]->restore(rolls_before[k]);
      for (std::size_t k = 0; k < free_nodes_.size(); ++k) motion_.set_free_state(free_nodes_[k], free_rolls_[k]->committed());
      if (assembly_) {
        composite_->place_components(saved.placements);
        assembly_->assemble();
        dual_->set_constraint(assembly_->constraint());
      }
      evaluate_at_solution();
      throw;
    }
    ++solves;
    inner_iterations += report.inner_iterations;
    evaluate_at_solution();
    if (free_nodes_.empty()) break;
    bool done = true;
    change = 0.0;
    for (std::size_t k = 0; k < free_nodes_.size(); ++k) {
      const double moment = options_.aerodynamic_moment ? free_moment(k) : 0.0;
      const double c = free_rolls_[k]->correct(moment);
      change = std::max(change, c);
      done = done && free_rolls_[k]->subiteration_done(c, solves);
    }
    if (done) break;
    for (std::size_t k = 0; k < free_nodes_.size(); ++k) motion_.set_free_state(free_nodes_[k], free_rolls_[k]->guess());
    back_to_saved();
  }
  for (std::size_t k = 0; k < free_nodes_.size(); ++k) {
    free_rolls_[k]->commit();
    motion_.set_free_state(free_nodes_[k], free_rolls_[k]->committed());
  }

  StepRecord rec;
  rec.step = report.step;
  rec.time = report.time;
  if (record_node_ >= 0) {
    const auto node = static_cast<std::size_t>(record_node_);
    const AngleState a = motion_.angle(node, rec.time);
    rec.phi = a.theta;
    rec.p = a.rate;
  }
  const ForceReport f = forces();
  rec.Cl = f.Cl;
  rec.CL = f.CL;
  rec.CD = f.CD;
  rec.CY = f.CY;
  rec.Cm = f.Cm;
  rec.Cn = f.Cn;
  if (record_node_ >= 0) {
    const AxisLine axis = motion_.axis(static_cast<std::size_t>(record_node_), rec.time);
    rec.roll_moment = dot(f.moment, axis.direction);
  }
  rec.inner_iterations = inner_iterations;
  rec.inner_drop_orders = report.inner_drop_orders;
  rec.inner_converged = report.inner_converged;
  rec.coupling_iterations = solves;
  rec.coupling_change = change;
  rec.max_gcl_defect = report.max_gcl_defect;
  if (assembly_) {
    const OversetStatistics& s = assembly_->statistics();
    rec.receptor_cells = s.receptor_cells;
    rec.hole_cells = s.hole_cells;
    rec.orphan_cells = s.orphan_cells;
    rec.assembly_seconds = assembly_seconds_;
    rec.conservation_error = overset_conservation_error(*residual_, r_, assembly_->roles(), options_.reference.area).mass();
  }
  rec.step_seconds = seconds_since(t0);
  return rec;
}

UnsteadySimulationState UnsteadySimulation::state() const {
  UnsteadySimulationState s;
  s.u = u_;
  if (turbulence_) s.turbulence.assign(turbulence_->state().begin(), turbulence_->state().end());
  s.dual_time = dual_->state();
  for (const auto& roll : free_rolls_) s.free_roll.push_back(roll->state());
  s.placements = composite_->placements();
  return s;
}

void UnsteadySimulation::restore(const UnsteadySimulationState& s) {
  if (s.u.size() != u_.size())
    throw std::invalid_argument("unsteady state: " + std::to_string(s.u.size()) + " cell states for " +
                                std::to_string(u_.size()) + " cells");
  if (turbulence_ && s.turbulence.size() != turbulence_->state().size())
    throw std::invalid_argument("unsteady state: turbulence state of the wrong size");
  if (s.free_roll.size() != free_rolls_.size())
    throw std::invalid_argument("unsteady state: " + std::to_string(s.free_roll.size()) + " free-roll states for " +
                                std::to_string(free_rolls_.size()) + " free nodes");
  if (s.placements.size() != composite_->num_components())
    throw std::invalid_argument("unsteady state: " + std::to_string(s.placements.size()) + " placements for " +
                                std::to_string(composite_->num_components()) + " components");
  dual_->resume(s.dual_time);
  u_ = s.u;
  if (turbulence_) std::copy(s.turbulence.begin(), s.turbulence.end(), turbulence_->state().begin());
  for (std::size_t k = 0; k < free_rolls_.size(); ++k) {
    free_rolls_[k]->restore(s.free_roll[k]);
    motion_.set_free_state(free_nodes_[k], free_rolls_[k]->committed());
  }
  composite_->place_components(s.placements);
  if (assembly_) {
    assembly_->assemble();
    dual_->set_constraint(assembly_->constraint());
  }
  evaluate_at_solution();
}

std::vector<CellField> UnsteadySimulation::snapshot_fields() const {
  std::vector<CellField> fields = flow_cell_fields(residual_->primitive(), gas_.gamma, gas_.gas_constant);
  if (assembly_)
    for (auto& f : assembly_->debug_fields()) fields.push_back(std::move(f));
  return fields;
}

// ---------------------------------------------------------------------------------------------------------
// Checkpoint

namespace {

constexpr const char* kFormat = "wingrock-unsteady-checkpoint";
constexpr std::int64_t kVersion = 1;

std::vector<double> flatten(std::span<const FlowVector> v) {
  std::vector<double> out;
  out.reserve(v.size() * 5);
  for (const auto& s : v) out.insert(out.end(), s.begin(), s.end());
  return out;
}
std::vector<double> flatten(std::span<const Vec3> v) {
  std::vector<double> out;
  out.reserve(v.size() * 3);
  for (const auto& s : v) out.insert(out.end(), s.begin(), s.end());
  return out;
}

}  // namespace

void write_unsteady_checkpoint(const std::filesystem::path& path, const UnsteadyCheckpoint& c) {
  const UnsteadySimulationState& s = c.state;
  try {
    datasets::H5WriteOptions options;
    options.chunk_threshold = std::numeric_limits<std::size_t>::max();
    datasets::ResultWriter writer(path, options);
    datasets::H5File& f = writer.file();
    f.write_attribute("/", "format", std::string(kFormat));
    f.write_attribute("/", "version", kVersion);
    f.write_attribute("/", "num_cells", static_cast<std::int64_t>(s.u.size()));
    f.write_attribute("/", "resolved_case", c.resolved_case);
    f.write_attribute("/", "mesh_fingerprint", c.mesh_fingerprint);
    f.write_attribute("/", "step", static_cast<std::int64_t>(s.dual_time.step));
    f.write_attribute("/", "time", s.dual_time.time);
    auto put = [&](const std::string& name, const std::vector<double>& values, std::size_t cols) {
      f.write_attribute("/", name + "_size", static_cast<std::int64_t>(values.size()));
      if (!values.empty()) f.write("/" + name, values, values.size() / cols, cols);
    };
    put("u", flatten(s.u), 5);
    put("turbulence", s.turbulence, 1);
    put("nodes", flatten(s.dual_time.nodes), 3);
    put("previous_nodes", flatten(s.dual_time.previous_nodes), 3);
    put("volumes", s.dual_time.volumes, 1);
    put("previous_volumes", s.dual_time.previous_volumes, 1);
    put("previous", flatten(s.dual_time.previous), 5);
    put("previous_turbulence", s.dual_time.previous_turbulence, 1);
    f.write_attribute("/", "free_roll_count", static_cast<std::int64_t>(s.free_roll.size()));
    for (std::size_t k = 0; k < s.free_roll.size(); ++k) put("free_roll_" + std::to_string(k), s.free_roll[k], 1);
    std::vector<double> placements;
    for (const RigidTransform& t : s.placements) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) placements.push_back(t.rotation(i, j));
      for (int i = 0; i < 3; ++i) placements.push_back(t.translation[i]);
    }
    put("placements", placements, 12);
    writer.commit();
  } catch (const datasets::H5Error& e) {
    throw CheckpointError(path.string() + ": cannot write the unsteady checkpoint: " + e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    throw CheckpointError(path.string() + ": cannot write the unsteady checkpoint: " + e.what());
  }
}

UnsteadyCheckpoint read_unsteady_checkpoint(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw CheckpointError(path.string() + ": checkpoint not found");
  UnsteadyCheckpoint c;
  UnsteadySimulationState& s = c.state;
  try {
    datasets::H5File f(path, datasets::H5File::Mode::read_only);
    if (!f.has_attribute("/", "format") || f.read_string_attribute("/", "format") != kFormat)
      throw CheckpointError(path.string() + ": not an unsteady wingrock checkpoint (attribute 'format' is not '" +
                            std::string(kFormat) + "')");
    if (f.read_int64_attribute("/", "version") != kVersion)
      throw CheckpointError(path.string() + ": unsupported unsteady checkpoint version");
    c.resolved_case = f.read_string_attribute("/", "resolved_case");
    c.mesh_fingerprint = f.read_string_attribute("/", "mesh_fingerprint");
    s.dual_time.step = static_cast<int>(f.read_int64_attribute("/", "step"));
    s.dual_time.time = f.read_double_attribute("/", "time");
    auto get = [&](const std::string& name) -> std::vector<double> {
      const std::int64_t size = f.read_int64_attribute("/", name + "_size");
      if (size == 0) return {};
      std::vector<double> v = f.read_doubles("/" + name).values;
      if (static_cast<std::int64_t>(v.size()) != size)
        throw CheckpointError(path.string() + ": dataset '/" + name + "' has " + std::to_string(v.size()) +
                              " values, expected " + std::to_string(size));
      return v;
    };
    auto states = [](const std::vector<double>& v) {
      std::vector<FlowVector> out(v.size() / 5);
      for (std::size_t i = 0; i < out.size(); ++i)
        for (int k = 0; k < 5; ++k) out[i][static_cast<std::size_t>(k)] = v[5 * i + static_cast<std::size_t>(k)];
      return out;
    };
    auto points = [](const std::vector<double>& v) {
      std::vector<Vec3> out(v.size() / 3);
      for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
      return out;
    };
    s.u = states(get("u"));
    s.turbulence = get("turbulence");
    s.dual_time.nodes = points(get("nodes"));
    s.dual_time.previous_nodes = points(get("previous_nodes"));
    s.dual_time.volumes = get("volumes");
    s.dual_time.previous_volumes = get("previous_volumes");
    s.dual_time.previous = states(get("previous"));
    s.dual_time.previous_turbulence = get("previous_turbulence");
    const std::int64_t rolls = f.read_int64_attribute("/", "free_roll_count");
    for (std::int64_t k = 0; k < rolls; ++k) s.free_roll.push_back(get("free_roll_" + std::to_string(k)));
    const std::vector<double> p = get("placements");
    for (std::size_t k = 0; k + 12 <= p.size(); k += 12) {
      RigidTransform t;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) t.rotation(i, j) = p[k + static_cast<std::size_t>(3 * i + j)];
      for (int i = 0; i < 3; ++i) t.translation[i] = p[k + 9 + static_cast<std::size_t>(i)];
      s.placements.push_back(t);
    }
  } catch (const datasets::H5Error& e) {
    throw CheckpointError(path.string() + ": cannot read the unsteady checkpoint: " + e.what());
  }
  return c;
}

}  // namespace wingrock::fullorder
