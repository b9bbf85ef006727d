#include "wingrock/unsteady_case.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "wingrock/command_context.hpp"
#include "wingrock/fullorder/background_mesh.hpp"
#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/fullorder/composite_mesh.hpp"
#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/flap_mesh.hpp"
#include "wingrock/solve_case.hpp"

namespace wingrock::cli {

namespace fo = wingrock::fullorder;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

OptionBounds open_closed(double lo, double hi) {
  OptionBounds b;
  b.min = lo;
  b.max = hi;
  b.min_exclusive = true;
  return b;
}

fo::Vec3 vec3(const std::vector<double>& v) { return {v.at(0), v.at(1), v.at(2)}; }

const std::vector<std::string> kComponentGenerators = {"delta_wing", "delta_flap", "background", "box", "cgns"};
const std::vector<std::string> kLaws = {"fixed", "fourier", "polynomial", "constant_rate", "ramp", "free_roll"};

// Which component keys each component generator reads.
const std::map<std::string, std::set<std::string>>& component_generator_keys() {
  static const std::map<std::string, std::set<std::string>> keys = {
      {"delta_wing", {"level", "wing", "wall_spacing_m", "cells_scale", "outer_spacing_m", "extent_c", "flaps"}},
      {"delta_flap", {"level", "wing", "side"}},
      {"background", {"level", "lower_m", "upper_m", "box_lower_m", "box_upper_m", "box_spacing_m", "stretching"}},
      {"box", {"cells", "lower_m", "upper_m"}},
      {"cgns", {"file"}},
  };
  return keys;
}

// Which motion keys each law reads (besides parent, law, axis, origin_m, axis_along_free_stream).
const std::map<std::string, std::set<std::string>>& law_keys() {
  static const std::map<std::string, std::set<std::string>> keys = {
      {"fixed", {"theta0_deg"}},
      {"fourier", {"frequency_Hz", "mean_deg", "amplitude_deg", "sin_deg", "cos_deg"}},
      {"polynomial", {"polynomial_deg", "hold_after_s"}},
      {"constant_rate", {"theta0_deg", "rate_deg_s", "rate_hat"}},
      {"ramp", {"theta0_deg", "rate_deg_s", "theta_end_deg"}},
      {"free_roll", {"theta0_deg", "rate_deg_s", "inertia_kg_m2", "viscous_friction_N_m_s", "coulomb_friction_N_m",
                     "spring_N_m_rad", "spring_neutral_deg", "angle_min_deg", "angle_max_deg", "restitution", "coupling",
                     "subiteration_tolerance_deg", "max_subiterations"}},
  };
  return keys;
}

[[noreturn]] void fail_key(const SolveCase& c, const std::string& key, const std::string& message) {
  throw UsageError(c.options.where(key) + ": key '" + key + "': " + message);
}

int to_int(std::int64_t v) { return static_cast<int>(std::clamp<std::int64_t>(v, -2147483647, 2147483647)); }

}  // namespace

bool is_mesh_motion_key(const std::string& key) { return key == "mesh.motion"; }

void declare_unsteady_options(OptionTable& t) {
  using T = OptionType;
  t.declare(optional_option_spec("mesh.motion", T::string, "",
                          "unsteady single-mesh cases: the motion node that moves the whole mesh rigidly (absent: fixed)"));
  // [time]
  t.declare(optional_option_spec("time.steps", T::integer, "",
                          "physical time steps; given = the case is unsteady (dual time stepping)", in_range(1, 100000000)));
  t.declare(optional_option_spec("time.time_step_s", T::number, "s", "physical time step (or time.steps_per_period)", greater_than(0)));
  t.declare(optional_option_spec("time.steps_per_period", T::integer, "",
                          "time step = period / N of the recorded node's fourier law (or time.time_step_s)",
                          in_range(1, 100000000)));
  t.declare(option_spec("time.scheme", T::choice, std::string("bdf2"), "", "bdf2 (first step bdf1) or bdf1", {}, {"bdf2", "bdf1"}));
  t.declare(option_spec("time.inner_iterations", T::integer, std::int64_t{40}, "", "pseudo-time iterations per physical step (at most)",
                    in_range(1, 100000)));
  t.declare(option_spec("time.inner_drop_orders", T::number, 3.0, "", "inner convergence: orders the inner residual must fall",
                    greater_than(0)));
  t.declare(optional_option_spec("time.inner_cfl_start", T::number, "",
                          "initial pseudo-time CFL of every inner solve; default 50 (solver.cfl_max, growth and GMRES "
                          "settings apply)",
                          greater_than(0)));
  t.declare(optional_option_spec("time.initial_state", T::string, "",
                                 "start from the flow (and turbulence) state of another run's unsteady checkpoint.h5 "
                                 "on the same composite mesh (relative to the case file), e.g. a run with the body held; "
                                 "the time levels start afresh (BDF1 first step); absent: the free stream"));
  t.declare(option_spec("time.inner_residual_floor", T::number, 0.0, "m^2",
                    "inner solves also stop below this scaled residual (0 = off; for flows that start at round-off)",
                    at_least(0)));
  t.declare(optional_option_spec("time.record_node", T::string, "",
                          "motion node whose angle, rate and body axes the records use; default: the first free node, "
                          "else the first moving one"));
  t.declare(option_spec("time.free_roll_aerodynamic_moment", T::boolean, true, "",
                    "verification only: false = free nodes feel no aerodynamic moment (spring, damper alone: an exact "
                    "solution)"));
  // [component.<name>]
  t.declare(option_spec("component.*.generator", T::choice, {}, "",
                    "component mesh: delta_wing (near-body grid), delta_flap (a trailing-edge flap of the wing preset, "
                    "in the wing's frame), background, box, or a CGNS file; the first component "
                    "in the file is the background",
                    {}, kComponentGenerators));
  t.declare(optional_option_spec("component.*.motion", T::string, "", "motion node the component moves with (absent: fixed)"));
  t.declare(optional_option_spec("component.*.overset_resolution_scale", T::number, "",
                                 "weight of this component in the overset rule \"the finer cell wins\": its cell volumes "
                                 "count times this (default 1; 0.125 = as if twice as fine per direction), so a near-body "
                                 "grid keeps the region it resolves although its outer cells are coarser than the "
                                 "background's",
                                 greater_than(0)));
  t.declare(optional_option_spec("component.*.level", T::string, "",
                                 "delta_wing, delta_flap, background: coarse, medium, fine (default coarse)"));
  t.declare(optional_option_spec("component.*.wing", T::choice, "",
                                 "delta_wing: the preset (default delta80_rounded); delta_flap: the wing whose flap it is "
                                 "(default delta65, the preset with flaps)",
                                 {}, {"delta80_rounded", "delta80_sharp", "delta65"}));
  t.declare(optional_option_spec("component.*.flaps", T::choice, "",
                                 "delta_wing with flaps: patches (flap_port, flap_starboard on the wing; default) or cut_out "
                                 "(the flap region left open for delta_flap components moving with the wing)",
                                 {}, {"patches", "cut_out"}));
  t.declare(optional_option_spec("component.*.side", T::choice, "",
                                 "delta_flap: port or starboard (required); its motion node rotates it about the hinge line "
                                 "(axis [0, 1, 0] through the hinge in the wing's frame: trailing edge down)",
                                 {}, {"port", "starboard"}));
  t.declare(optional_option_spec("component.*.wall_spacing_m", T::number, "m", "delta_wing: first cell height at the coarse level",
                          greater_than(0)));
  t.declare(optional_option_spec("component.*.cells_scale", T::number, "",
                                 "delta_wing: multiplies every lattice cell count of the level (default 1)",
                                 in_range(0.4, 1.0)));
  t.declare(optional_option_spec("component.*.outer_spacing_m", T::number, "m",
                                 "delta_wing: largest cell in the outer blocks at the coarse level (halved per level); "
                                 "the blocks get the cells it needs (default: none, the level's counts). For an overset "
                                 "near-body grid, about the background's box spacing",
                                 greater_than(0)));
  t.declare(optional_option_spec("component.*.extent_c", T::number_array, "",
                          "delta_wing: outer box [upstream, downstream, lateral, vertical] in root chords (default "
                          "[1, 4, 1, 1], seed 002's overset block)",
                          greater_than(0)));
  t.declare(optional_option_spec("component.*.lower_m", T::vector3, "m", "background, box: lower corner"));
  t.declare(optional_option_spec("component.*.upper_m", T::vector3, "m", "background, box: upper corner"));
  t.declare(optional_option_spec("component.*.box_lower_m", T::vector3, "m", "background: lower corner of the refinement box"));
  t.declare(optional_option_spec("component.*.box_upper_m", T::vector3, "m", "background: upper corner of the refinement box"));
  t.declare(optional_option_spec("component.*.box_spacing_m", T::number, "m", "background: cell size in the refinement box",
                          greater_than(0)));
  t.declare(optional_option_spec("component.*.stretching", T::number, "", "background: growth ratio outside the box", in_range(1, 2)));
  t.declare(optional_option_spec("component.*.cells", T::vector3, "", "box: cells in x, y, z (integers)", at_least(1)));
  t.declare(optional_option_spec("component.*.file", T::string, "", "cgns: the mesh file (relative to the case file)"));
  // [motion.<node>]
  t.declare(optional_option_spec("motion.*.parent", T::string, "", "parent node (absent: the fixed background frame)"));
  t.declare(option_spec("motion.*.law", T::choice, {}, "",
                    "theta(t): fixed, fourier (forced oscillation), polynomial, constant_rate (rotation), ramp (slow "
                    "sweep), free_roll (1-DOF rigid body driven by the flow)",
                    {}, kLaws));
  t.declare(optional_option_spec("motion.*.axis", T::vector3, "",
                          "rotation axis in the parent frame (mesh axes); default [-1, 0, 0] = body x, positive right "
                          "wing down"));
  t.declare(optional_option_spec("motion.*.origin_m", T::vector3, "m",
                          "a point of the axis, parent frame; default [0, 0, 0] (the rig: reference.moment_center_m)"));
  t.declare(optional_option_spec("motion.*.axis_along_free_stream", T::boolean, "",
                          "constant_rate: rotate about the free-stream direction (conical rotation, rotary balance)"));
  t.declare(optional_option_spec("motion.*.theta0_deg", T::number, "deg", "initial / fixed angle (default 0)"));
  t.declare(optional_option_spec("motion.*.rate_deg_s", T::number, "deg/s", "constant_rate, ramp: rate; free_roll: initial rate"));
  t.declare(optional_option_spec("motion.*.rate_hat", T::number, "",
                          "constant_rate: rate as Omega b / (2 V) (reference.span_m, free-stream speed)"));
  t.declare(optional_option_spec("motion.*.theta_end_deg", T::number, "deg", "ramp: the angle where the ramp stops"));
  t.declare(optional_option_spec("motion.*.frequency_Hz", T::number, "Hz", "fourier: fundamental frequency", greater_than(0)));
  t.declare(optional_option_spec("motion.*.mean_deg", T::number, "deg", "fourier: mean angle phi0 (default 0)"));
  t.declare(optional_option_spec("motion.*.amplitude_deg", T::number, "deg",
                          "fourier: amplitude of sin(2 pi f t) (shorthand for sin_deg = [amplitude])"));
  t.declare(optional_option_spec("motion.*.sin_deg", T::number_array, "deg", "fourier: b_1 ... b_K of sin(2 pi k f t)"));
  t.declare(optional_option_spec("motion.*.cos_deg", T::number_array, "deg", "fourier: a_1 ... a_K of cos(2 pi k f t)"));
  t.declare(optional_option_spec("motion.*.polynomial_deg", T::number_array, "deg/s^k", "polynomial: c_0 ... c_N of sum c_k t^k"));
  t.declare(optional_option_spec("motion.*.hold_after_s", T::number, "s", "polynomial: held at its value after this time",
                          at_least(0)));
  t.declare(optional_option_spec("motion.*.inertia_kg_m2", T::number, "kg m^2", "free_roll: moment of inertia about the axis (required)",
                          greater_than(0)));
  t.declare(optional_option_spec("motion.*.viscous_friction_N_m_s", T::number, "N m s/rad", "free_roll: viscous bearing friction",
                          at_least(0)));
  t.declare(optional_option_spec("motion.*.coulomb_friction_N_m", T::number, "N m", "free_roll: Coulomb bearing friction (seed 001: 3.5)",
                          at_least(0)));
  t.declare(optional_option_spec("motion.*.spring_N_m_rad", T::number, "N m/rad", "free_roll: linear spring (verification, balances)",
                          at_least(0)));
  t.declare(optional_option_spec("motion.*.spring_neutral_deg", T::number, "deg", "free_roll: neutral angle of the spring"));
  t.declare(optional_option_spec("motion.*.angle_min_deg", T::number, "deg", "free_roll: lower stop (default none)"));
  t.declare(optional_option_spec("motion.*.angle_max_deg", T::number, "deg", "free_roll: upper stop (default none)"));
  t.declare(optional_option_spec("motion.*.restitution", T::number, "", "free_roll: rebound factor at a stop", in_range(0, 1)));
  t.declare(optional_option_spec("motion.*.coupling", T::choice, "",
                          "free_roll: loose (one flow solve per step, predictor-corrector) or strong (sub-iterations); "
                          "default strong",
                          {}, {"loose", "strong"}));
  t.declare(optional_option_spec("motion.*.subiteration_tolerance_deg", T::number, "deg",
                          "free_roll, strong: sub-iterate until the angle changes less than this (default 1e-6 deg)",
                          greater_than(0)));
  t.declare(optional_option_spec("motion.*.max_subiterations", T::integer, "", "free_roll, strong: at most this many flow solves per step",
                          in_range(1, 1000)));
  // [overset]
  const fo::OversetOptions ov;
  t.declare(option_spec("overset.fringe_layers", T::integer, std::int64_t{ov.fringe_layers}, "", "receptor layers around field cells",
                    in_range(2, 10)));
  t.declare(option_spec("overset.interpolation", T::choice, ov.interpolation, "", "donor stencil", {}, fo::overset_interpolation_names()));
  t.declare(option_spec("overset.implicit_hole_cutting", T::boolean, ov.implicit_hole_cutting, "", "the finer cell wins"));
  t.declare(option_spec("overset.wall_hole_cutting", T::boolean, ov.wall_hole_cutting, "", "cells inside another component's walls are holes"));
  t.declare(option_spec("overset.min_donor_quality", T::number, ov.min_donor_quality, "",
                    "1 / sum |w| below this: donor-cell fallback", open_closed(0, 1)));
  t.declare(option_spec("overset.orphan_rule", T::choice, ov.orphan_rule, "", "orphans: nearest donor (counted) or an error", {},
                    {"nearest_donor", "error"}));
  t.declare(option_spec("overset.search_candidates", T::integer, std::int64_t{ov.search_candidates}, "",
                    "nearest donor centroids tested for containment", in_range(1, 1000)));
  // [output] (unsteady)
  t.declare(option_spec("output.campaign", T::string, std::string("campaign.h5"), "",
                    "unsteady: the campaign store the run's record goes into (relative to the output folder)"));
  t.declare(optional_option_spec("output.record_name", T::string, "", "unsteady: the record's name; default: the case file's stem"));
  t.declare(option_spec("output.record_kind", T::choice, std::string("auto"), "",
                    "unsteady: campaign record kind; auto = free with a free node, forced (fourier), rotary "
                    "(constant_rate), static (ramp, fixed)",
                    {}, {"auto", "static", "forced", "rotary", "free"}));
  t.declare(option_spec("output.snapshot_interval", T::integer, std::int64_t{0}, "",
                    "unsteady: CGNS snapshot every N steps with the overset roles (0 = only the final state)", at_least(0)));
}

void add_unsteady_section_intros(std::map<std::string, std::string>& sections) {
  sections["time"] =
      "Unsteady runs (dual time stepping, fullorder/unsteady_simulation.hpp). Giving `steps` makes the case unsteady; "
      "exactly one of `time_step_s` and `steps_per_period` sets the step. `output.checkpoint_interval` and "
      "`output.progress_interval` count physical steps in unsteady runs.";
  sections["component.<name>"] =
      "Overset component grids, one table per component, e.g. `[component.wing]`. The first component in the file is the "
      "background; the others must lie inside it. Patches become `<component>:<patch>` (boundary tables "
      "`[boundary.\"wing:farfield\"]`); the far field of the background defaults to farfield, that of the others to "
      "overset (a delta_flap's outer patch `overset` too). Trailing-edge flaps that move relative to the wing: the wing "
      "with `flaps = \"cut_out\"` and one `delta_flap` component per side, each with a motion node whose parent is the "
      "wing's node (rotation about the hinge line; fullorder/flap_mesh.hpp).";
  sections["motion.<name>"] =
      "Motion nodes, one table per node, e.g. `[motion.wing]` (fullorder/motion_tree.hpp): each moves relative to its "
      "parent by theta(t) about its axis. A parameter of another law is an error.";
  sections["overset"] = "Overset assembly (fullorder/overset_assembly.hpp), re-assembled every physical step.";
}

void finish_unsteady_case(SolveCase& c) {
  const ResolvedOptions& o = c.options;
  UnsteadyCase& u = c.unsteady;
  u.enabled = o.has("time.steps");
  const std::vector<std::string> component_names = o.names_of("component.*.generator");
  const std::vector<std::string> node_names = [&] {
    std::vector<std::string> names;
    for (const auto& [key, e] : o.entries()) {
      if (key.rfind("motion.", 0) != 0) continue;
      const auto dot = key.find('.', 7);
      const std::string name = key.substr(7, dot - 7);
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    // file order
    std::stable_sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
      auto line = [&](const std::string& n) {
        int best = 1 << 30;
        for (const auto& [key, e] : o.entries())
          if (key.rfind("motion." + n + ".", 0) == 0 && e.line > 0) best = std::min(best, e.line);
        return best;
      };
      return line(a) < line(b);
    });
    return names;
  }();
  for (const auto& [key, e] : o.entries()) {  // component tables without a generator
    if (key.rfind("component.", 0) != 0) continue;
    const std::string name = key.substr(10, key.find('.', 10) - 10);
    if (!o.has("component." + name + ".generator"))
      fail_key(c, key, "component '" + name + "' has no generator (add component." + name + ".generator)");
  }
  if (!u.enabled) {
    for (const auto& [key, e] : o.entries())
      if (e.line > 0 && (key.rfind("time.", 0) == 0 || key.rfind("component.", 0) == 0 || key.rfind("motion.", 0) == 0 ||
                         key.rfind("overset.", 0) == 0 || key == "mesh.motion"))
        fail_key(c, key, "used only by unsteady cases: add time.steps (physical time steps) to [time]");
    for (const char* key : {"time.scheme", "time.inner_iterations", "time.inner_drop_orders", "time.inner_residual_floor",
                            "time.free_roll_aerodynamic_moment", "overset.fringe_layers", "overset.interpolation",
                            "overset.implicit_hole_cutting", "overset.wall_hole_cutting", "overset.min_donor_quality",
                            "overset.orphan_rule", "overset.search_candidates", "output.campaign", "output.record_kind",
                            "output.snapshot_interval"})
      c.options.erase(key);
    return;
  }

  // Components.
  for (const auto& name : component_names) {
    ComponentCase comp;
    comp.name = name;
    if (name.find(fo::component_patch_separator) != std::string::npos)
      fail_key(c, "component." + name + ".generator", "component names must not contain ':'");
    comp.generator = o.string("component." + name + ".generator");
    if (o.has("component." + name + ".motion")) comp.motion = o.string("component." + name + ".motion");
    const auto& used = component_generator_keys().at(comp.generator);
    for (const auto& [generator, keys] : component_generator_keys())
      for (const auto& k : keys)
        if (!used.count(k) && o.given("component." + name + "." + k))
          fail_key(c, "component." + name + "." + k, "not used by component generator \"" + comp.generator + "\"");
    if (comp.generator == "cgns" && !o.has("component." + name + ".file"))
      fail_key(c, "component." + name + ".generator", "generator 'cgns' needs component." + name + ".file");
    if (comp.generator == "delta_flap" && !o.has("component." + name + ".side"))
      fail_key(c, "component." + name + ".generator", "generator 'delta_flap' needs component." + name + ".side (port or starboard)");
    if (comp.generator == "box")
      for (const char* k : {"cells", "lower_m", "upper_m"})
        if (!o.has("component." + name + "." + k))
          fail_key(c, "component." + name + ".generator", std::string("generator 'box' needs component.") + name + "." + k);
    u.components.push_back(comp);
  }
  if (!u.components.empty() && u.components.size() < 2)
    fail_key(c, "component." + u.components[0].name + ".generator",
             "an overset case needs at least two components (a background and a grid inside it); use [mesh] for one grid");
  if (o.has("mesh.motion")) {
    if (!u.components.empty()) fail_key(c, "mesh.motion", "not used with [component.<name>] tables (use component.<name>.motion)");
    u.mesh_motion = o.string("mesh.motion");
  }

  // Motion nodes.
  for (const auto& name : node_names) {
    const std::string base = "motion." + name + ".";
    if (!o.has(base + "law")) fail_key(c, c.options.has(base + "parent") ? base + "parent" : base + "law",
                                       "motion node '" + name + "' has no law (add " + base + "law)");
    fo::MotionNodeSpec s;
    s.name = name;
    s.key = "motion." + name;
    if (o.has(base + "parent")) s.parent = o.string(base + "parent");
    const std::string law = o.string(base + "law");
    s.law.kind = fo::motion_law_kind_from_string(law, base + "law");
    const auto& used = law_keys().at(law);
    for (const auto& [l, keys] : law_keys())
      for (const auto& k : keys)
        if (!used.count(k) && o.given(base + k)) fail_key(c, base + k, "not used by law \"" + law + "\"");
    auto num = [&](const std::string& k, double def) { return o.has(base + k) ? o.number(base + k) : def; };
    s.axis_direction = o.has(base + "axis") ? vec3(o.numbers(base + "axis")) : fo::Vec3{-1.0, 0.0, 0.0};
    if (o.has(base + "axis_along_free_stream") && o.boolean(base + "axis_along_free_stream")) {
      if (law != "constant_rate") fail_key(c, base + "axis_along_free_stream", "used only by law \"constant_rate\"");
      if (o.given(base + "axis")) fail_key(c, base + "axis", "give either axis or axis_along_free_stream = true");
      s.axis_direction = fo::free_stream_direction(c.free_stream.alpha, c.free_stream.beta);
    }
    s.axis_origin = o.has(base + "origin_m") ? vec3(o.numbers(base + "origin_m")) : fo::Vec3{0.0, 0.0, 0.0};
    s.law.theta0 = num("theta0_deg", 0.0) * kDeg;
    s.law.rate = num("rate_deg_s", 0.0) * kDeg;
    if (o.has(base + "rate_hat")) {
      if (o.has(base + "rate_deg_s")) fail_key(c, base + "rate_hat", "give either rate_deg_s or rate_hat");
      s.law.rate = o.number(base + "rate_hat") * 2.0 * c.free_stream.speed / c.reference.span;
    }
    if (law == "ramp") {
      if (!o.has(base + "theta_end_deg") || !o.has(base + "rate_deg_s"))
        fail_key(c, base + "law", "ramp needs " + base + "rate_deg_s and " + base + "theta_end_deg");
      s.law.theta_end = o.number(base + "theta_end_deg") * kDeg;
    }
    if (law == "constant_rate" && !o.has(base + "rate_deg_s") && !o.has(base + "rate_hat"))
      fail_key(c, base + "law", "constant_rate needs " + base + "rate_deg_s or " + base + "rate_hat");
    if (law == "fourier") {
      if (!o.has(base + "frequency_Hz")) fail_key(c, base + "law", "fourier needs " + base + "frequency_Hz");
      s.law.frequency = o.number(base + "frequency_Hz");
      s.law.a0 = num("mean_deg", 0.0) * kDeg;
      if (o.has(base + "amplitude_deg") && o.has(base + "sin_deg"))
        fail_key(c, base + "amplitude_deg", "give either amplitude_deg or sin_deg");
      if (o.has(base + "amplitude_deg")) s.law.sin_coefficients = {o.number(base + "amplitude_deg") * kDeg};
      if (o.has(base + "sin_deg"))
        for (double v : o.numbers(base + "sin_deg")) s.law.sin_coefficients.push_back(v * kDeg);
      if (o.has(base + "cos_deg"))
        for (double v : o.numbers(base + "cos_deg")) s.law.cos_coefficients.push_back(v * kDeg);
    }
    if (law == "polynomial") {
      if (!o.has(base + "polynomial_deg")) fail_key(c, base + "law", "polynomial needs " + base + "polynomial_deg");
      for (double v : o.numbers(base + "polynomial_deg")) s.law.polynomial.push_back(v * kDeg);
      if (o.has(base + "hold_after_s")) s.law.hold_after = o.number(base + "hold_after_s");
    }
    if (law == "free_roll") {
      if (!o.has(base + "inertia_kg_m2"))
        fail_key(c, base + "law", "free_roll needs " + base + "inertia_kg_m2 (the moment of inertia about the axis, kg m^2)");
      fo::FreeRollOptions& f = s.law.free_roll;
      f.inertia = o.number(base + "inertia_kg_m2");
      f.viscous_friction = num("viscous_friction_N_m_s", 0.0);
      f.coulomb_friction = num("coulomb_friction_N_m", 0.0);
      f.spring_stiffness = num("spring_N_m_rad", 0.0);
      f.spring_neutral = num("spring_neutral_deg", 0.0) * kDeg;
      if (o.has(base + "angle_min_deg")) f.angle_min = o.number(base + "angle_min_deg") * kDeg;
      if (o.has(base + "angle_max_deg")) f.angle_max = o.number(base + "angle_max_deg") * kDeg;
      f.restitution = num("restitution", 0.0);
      if (o.has(base + "coupling")) f.coupling = o.string(base + "coupling");
      f.subiteration_tolerance = num("subiteration_tolerance_deg", 1e-6) * kDeg;
      if (o.has(base + "max_subiterations")) f.max_subiterations = to_int(o.integer(base + "max_subiterations"));
      if (const std::string p = f.validate(s.key); !p.empty()) throw UsageError(c.options.where(base + "law") + ": " + p);
    }
    u.motion.push_back(std::move(s));
  }
  // Every component's node exists (MotionTree checks parents, loops and laws in build_motion_tree).
  auto check_node = [&](const std::string& node, const std::string& key) {
    if (node.empty()) return;
    if (std::find(node_names.begin(), node_names.end(), node) == node_names.end()) {
      std::string list;
      for (const auto& n : node_names) list += (list.empty() ? "" : ", ") + n;
      fail_key(c, key, "no motion node '" + node + "' (nodes: " + (list.empty() ? std::string("none") : list) + ")");
    }
  };
  for (const auto& comp : u.components) check_node(comp.motion, "component." + comp.name + ".motion");
  check_node(u.mesh_motion, "mesh.motion");
  (void)build_motion_tree(c);  // loops, unknown parents: errors now, before any mesh is built

  // Time step.
  fo::UnsteadyOptions& opt = u.options;
  opt.steps = to_int(o.integer("time.steps"));
  if (o.has("time.record_node")) {
    opt.record_node = o.string("time.record_node");
    check_node(opt.record_node, "time.record_node");
  }
  const fo::MotionNodeSpec* recorded = nullptr;
  for (const auto& s : u.motion)
    if (s.name == opt.record_node) recorded = &s;
  if (!recorded)
    for (const auto& s : u.motion)
      if (s.law.kind == fo::MotionLawKind::free_roll && !recorded) recorded = &s;
  if (!recorded) {
    std::vector<std::string> attached;
    for (const auto& comp : u.components) attached.push_back(comp.motion);
    attached.push_back(u.mesh_motion);
    for (const auto& name : attached)
      for (const auto& s : u.motion)
        if (!recorded && s.name == name) recorded = &s;
  }
  const bool has_dt = o.has("time.time_step_s"), has_per = o.has("time.steps_per_period");
  if (has_dt == has_per) fail_key(c, "time.steps", "give exactly one of time.time_step_s and time.steps_per_period");
  if (has_dt) {
    opt.dual_time.time_step = o.number("time.time_step_s");
  } else {
    const fo::MotionNodeSpec* periodic = recorded && recorded->law.kind == fo::MotionLawKind::fourier ? recorded : nullptr;
    if (!periodic) fail_key(c, "time.steps_per_period", "needs a fourier law on the recorded motion node (its period)");
    opt.dual_time.time_step = 1.0 / (periodic->law.frequency * static_cast<double>(o.integer("time.steps_per_period")));
  }
  opt.dual_time.order = o.string("time.scheme") == "bdf1" ? 1 : 2;
  opt.dual_time.inner = c.solver;
  opt.dual_time.inner.max_iterations = to_int(o.integer("time.inner_iterations"));
  opt.dual_time.inner.residual_drop_orders = o.number("time.inner_drop_orders");
  opt.dual_time.inner.cfl_start = o.has("time.inner_cfl_start") ? o.number("time.inner_cfl_start") : 50.0;
  opt.dual_time.inner_residual_floor = o.number("time.inner_residual_floor");
  opt.aerodynamic_moment = o.boolean("time.free_roll_aerodynamic_moment");
  if (const std::string p = opt.dual_time.validate(); !p.empty()) throw UsageError(c.file.string() + ": [time]: " + p);

  opt.overset.fringe_layers = to_int(o.integer("overset.fringe_layers"));
  opt.overset.interpolation = o.string("overset.interpolation");
  opt.overset.implicit_hole_cutting = o.boolean("overset.implicit_hole_cutting");
  opt.overset.wall_hole_cutting = o.boolean("overset.wall_hole_cutting");
  opt.overset.min_donor_quality = o.number("overset.min_donor_quality");
  opt.overset.orphan_rule = o.string("overset.orphan_rule");
  opt.overset.search_candidates = to_int(o.integer("overset.search_candidates"));
  for (const auto& name : component_names)
    if (o.has("component." + name + ".overset_resolution_scale"))
      opt.overset.resolution_scales.push_back({name, o.number("component." + name + ".overset_resolution_scale")});
  if (const std::string p = opt.overset.validate(); !p.empty()) throw UsageError(c.file.string() + ": [overset]: " + p);
  if (!u.overset()) {
    std::vector<std::string> defaults;
    for (const auto& [key, e] : o.entries())
      if (key.rfind("overset.", 0) == 0) {
        if (e.line > 0) fail_key(c, key, "used only by overset cases ([component.<name>] tables)");
        defaults.push_back(key);
      }
    for (const auto& key : defaults) c.options.erase(key);  // so the resolved case loads back
  }

  opt.reference = c.reference;
  if (c.turbulent) {
    opt.turbulence_model = c.turbulence_model;
    opt.turbulence = c.turbulence;
  }

  // Output.
  std::string kind = o.string("output.record_kind");
  if (kind == "auto") {
    kind = "static";
    if (recorded) switch (recorded->law.kind) {
        case fo::MotionLawKind::free_roll: kind = "free"; break;
        case fo::MotionLawKind::fourier: kind = "forced"; break;
        case fo::MotionLawKind::constant_rate: kind = "rotary"; break;
        default: kind = "static"; break;
      }
  }
  if (kind == "forced" && !(recorded && recorded->law.kind == fo::MotionLawKind::fourier && !recorded->law.sin_coefficients.empty()))
    fail_key(c, "output.record_kind", "forced records need a fourier law with a sine amplitude on the recorded node");
  u.record_kind = kind;
  if (o.has("time.initial_state")) {
    std::filesystem::path path = o.string("time.initial_state");
    if (path.empty()) fail_key(c, "time.initial_state", "expected a checkpoint file, got an empty string");
    u.initial_state = path.is_relative() ? c.directory / path : path;
  }
  u.record_name = o.has("output.record_name") ? o.string("output.record_name") : c.file.stem().string();
  if (u.record_name.empty()) u.record_name = "run";
  for (char& ch : u.record_name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.')) ch = '_';
  u.campaign_path = o.string("output.campaign");
  u.snapshot_interval = to_int(o.integer("output.snapshot_interval"));
  u.checkpoint_interval = to_int(o.integer("output.checkpoint_interval"));
  u.progress_interval = to_int(o.integer("output.progress_interval"));
}

fo::MotionTree build_motion_tree(const SolveCase& c) {
  try {
    return fo::MotionTree(c.unsteady.motion);
  } catch (const fo::MotionError& e) {
    // The message names the key ("motion.wing -> motion.flap -> motion.wing: ..."); add the file and line.
    std::string where = c.file.string();
    for (const auto& s : c.unsteady.motion)
      if (std::string(e.what()).find(s.key) != std::string::npos) {
        where = c.options.where(s.key + (c.options.has(s.key + ".parent") ? ".parent" : ".law"));
        break;
      }
    throw UsageError(where + ": " + e.what());
  }
}

namespace {

fo::MeshLevel component_level(const SolveCase& c, const std::string& base) {
  const std::string key = base + "level";
  if (!c.options.has(key)) return fo::MeshLevel::coarse;
  const std::string& name = c.options.string(key);
  if (name == "coarse") return fo::MeshLevel::coarse;
  if (name == "medium") return fo::MeshLevel::medium;
  if (name == "fine") return fo::MeshLevel::fine;
  fail_key(c, key, "expected coarse, medium or fine, got '" + name + "'");
}

fo::Mesh build_component_mesh(const SolveCase& c, const ComponentCase& comp) {
  const ResolvedOptions& o = c.options;
  const std::string base = "component." + comp.name + ".";
  try {
    if (comp.generator == "delta_flap") {
      const std::string wing = o.has(base + "wing") ? o.string(base + "wing") : std::string("delta65");
      fo::FlapMeshSpec spec;
      spec.wing = wing == "delta65" ? fo::delta65_spec() : fo::delta80_spec(wing == "delta80_sharp" ? "sharp" : "rounded");
      if (!spec.wing.flaps.enabled) fail_key(c, base + "wing", "the wing preset '" + wing + "' has no flaps (delta65 has)");
      spec.wing.flaps.cut_out = true;
      spec.side = fo::parse_flap_side(o.string(base + "side"));
      spec.level = component_level(c, base);
      if (const auto p = spec.validate(); !p.empty()) throw UsageError(o.where(base + "generator") + ": [component." + comp.name + "]: " + p);
      return fo::flap_mesh_in_wing_frame(spec);
    }
    if (comp.generator == "delta_wing") {
      const std::string wing = o.has(base + "wing") ? o.string(base + "wing") : std::string("delta80_rounded");
      fo::DeltaWingSpec spec = wing == "delta65" ? fo::delta65_spec() : fo::delta80_spec(wing == "delta80_sharp" ? "sharp" : "rounded");
      spec.level = component_level(c, base);
      if (o.has(base + "flaps") && o.string(base + "flaps") == "cut_out") {
        if (!spec.flaps.enabled) fail_key(c, base + "flaps", "the wing preset '" + wing + "' has no flaps (delta65 has)");
        spec.flaps.cut_out = true;
      }
      spec.extent = {1.0, 4.0, 1.0, 1.0};  // a near-body grid's default: seed 002's overset block
      apply_delta_wing_keys(c, base, spec);
      if (const auto p = spec.validate(); !p.empty()) throw UsageError(o.where(base + "generator") + ": [component." + comp.name + "]: " + p);
      return fo::delta_wing_mesh(spec);
    }
    if (comp.generator == "background") {
      fo::BackgroundMeshSpec spec;
      auto v = [&](const char* k, fo::Vec3 def) { return o.has(base + k) ? vec3(o.numbers(base + k)) : def; };
      spec.lower = v("lower_m", spec.lower);
      spec.upper = v("upper_m", spec.upper);
      spec.box_lower = v("box_lower_m", spec.box_lower);
      spec.box_upper = v("box_upper_m", spec.box_upper);
      if (o.has(base + "box_spacing_m")) spec.box_spacing = o.number(base + "box_spacing_m");
      if (o.has(base + "stretching")) spec.stretching = o.number(base + "stretching");
      spec.level = component_level(c, base);
      if (const auto p = spec.validate(); !p.empty()) throw UsageError(o.where(base + "generator") + ": [component." + comp.name + "]: " + p);
      return fo::background_mesh(spec);
    }
    if (comp.generator == "box") {
      const auto& n = o.numbers(base + "cells");
      for (double x : n)
        if (x != std::floor(x) || x > 1e6) fail_key(c, base + "cells", "expected whole numbers <= 1e6");
      const fo::Vec3 lo = vec3(o.numbers(base + "lower_m")), hi = vec3(o.numbers(base + "upper_m"));
      for (int k = 0; k < 3; ++k)
        if (!(hi[static_cast<std::size_t>(k)] > lo[static_cast<std::size_t>(k)]))
          fail_key(c, base + "upper_m", "expected upper_m > lower_m in every direction");
      fo::BlockMeshSpec spec;
      spec.ni = static_cast<int>(n[0]);
      spec.nj = static_cast<int>(n[1]);
      spec.nk = static_cast<int>(n[2]);
      spec.patch_names = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
      spec.map = [lo, hi](double x, double y, double z) {
        return fo::Vec3{lo[0] + (hi[0] - lo[0]) * x, lo[1] + (hi[1] - lo[1]) * y, lo[2] + (hi[2] - lo[2]) * z};
      };
      if (const auto p = spec.validate(); !p.empty()) throw UsageError(o.where(base + "generator") + ": [component." + comp.name + "]: " + p);
      return fo::block_mesh(spec);
    }
    std::filesystem::path path = o.string(base + "file");
    if (path.is_relative()) path = c.directory / path;
    std::error_code error;
    if (!std::filesystem::exists(path, error)) fail_key(c, base + "file", "mesh file '" + path.string() + "' not found");
    return fo::read_cgns(path);
  } catch (const fo::MeshError& e) {
    throw UsageError(o.where(base + "generator") + ": component '" + comp.name + "': " + e.what());
  }
}

}  // namespace

std::vector<fo::UnsteadyComponent> build_unsteady_components(SolveCase& c) {
  std::vector<fo::UnsteadyComponent> out;
  if (c.unsteady.components.empty()) {
    out.push_back({"mesh", build_case_mesh(c), c.unsteady.mesh_motion});
    return out;
  }
  for (const auto& comp : c.unsteady.components) out.push_back({comp.name, build_component_mesh(c, comp), comp.motion});
  return out;
}

std::vector<std::string> composite_patch_names(const std::vector<fo::UnsteadyComponent>& components) {
  std::vector<std::string> names;
  for (const auto& comp : components)
    for (const auto& p : comp.mesh.patches()) names.push_back(fo::CompositeMesh::patch_name(comp.name, p.name));
  return names;
}

std::string default_component_kind(const SolveCase& c, const std::string& patch) {
  const auto slash = patch.find(fo::component_patch_separator);
  if (slash == std::string::npos) return "";
  const std::string component = patch.substr(0, slash), local = patch.substr(slash + 1);
  const auto& comps = c.unsteady.components;
  const auto it = std::find_if(comps.begin(), comps.end(), [&](const ComponentCase& k) { return k.name == component; });
  if (it == comps.end()) return "";
  const bool background = it == comps.begin();
  const std::string outer = background ? "farfield" : "overset";
  const bool viscous = c.spatial.model == fo::FlowModel::navier_stokes;
  if (it->generator == "background" || it->generator == "box") return outer;
  if (it->generator == "delta_wing") return local == "farfield" ? outer : (viscous ? "no_slip_wall" : "slip_wall");
  if (it->generator == "delta_flap") return local == "overset" ? outer : (viscous ? "no_slip_wall" : "slip_wall");
  return "";
}

std::unique_ptr<fo::UnsteadySimulation> build_unsteady_simulation(SolveCase& c) {
  std::vector<fo::UnsteadyComponent> components = build_unsteady_components(c);
  const bool single = c.unsteady.components.empty();
  if (single) {
    resolve_boundaries(c, components.front().mesh);
  } else {
    resolve_boundaries(c, composite_patch_names(components));
  }
  std::vector<fo::PatchBoundary> boundaries = c.boundaries;
  if (single)
    for (auto& b : boundaries) b.patch = fo::CompositeMesh::patch_name("mesh", b.patch);
  fo::MotionTree tree = build_motion_tree(c);
  try {
    return std::make_unique<fo::UnsteadySimulation>(std::move(components), std::move(boundaries), std::move(tree), c.gas,
                                                    c.free_stream.primitive, c.spatial, c.unsteady.options);
  } catch (const fo::OversetError& e) {
    // Name the component the message names (a component outside the background), else the first one.
    std::string key = "component." + c.unsteady.components.front().name + ".generator";
    for (const auto& comp : c.unsteady.components)
      if (std::string(e.what()).find("'" + comp.name + "'") != std::string::npos) key = "component." + comp.name + ".generator";
    throw UsageError(c.options.where(key) + ": [" + key.substr(0, key.rfind('.')) + "]: overset assembly: " + e.what());
  } catch (const fo::MotionError& e) {
    throw UsageError(c.file.string() + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(c.file.string() + ": " + e.what());
  }
}

}  // namespace wingrock::cli
