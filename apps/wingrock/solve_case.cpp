#include "wingrock/solve_case.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "wingrock/command_context.hpp"
#include "wingrock/fullorder/background_mesh.hpp"
#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/fullorder/composite_mesh.hpp"
#include "wingrock/fullorder/convective_flux.hpp"
#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/tmr_flat_plate_mesh.hpp"
#include "wingrock/fullorder/viscous_flux.hpp"

namespace wingrock::cli {

namespace fo = wingrock::fullorder;

namespace {

constexpr double kPi = std::numbers::pi;


std::vector<double> vec(const fo::Vec3& v) { return {v[0], v[1], v[2]}; }
fo::Vec3 vec3(const std::vector<double>& v) { return {v.at(0), v.at(1), v.at(2)}; }

OptionBounds bounds_min_max(double lo, double hi, bool lo_exclusive = false, bool hi_exclusive = false) {
  OptionBounds b;
  b.min = lo;
  b.max = hi;
  b.min_exclusive = lo_exclusive;
  b.max_exclusive = hi_exclusive;
  return b;
}

const std::vector<std::string> kGenerators = {"box", "channel", "tmr_flat_plate", "delta_wing", "background", "cgns"};

// Which mesh keys each generator reads (a key given for another generator is an error, not silently ignored).
const std::map<std::string, std::set<std::string>>& generator_keys() {
  static const std::map<std::string, std::set<std::string>> keys = {
      {"box", {"mesh.cells", "mesh.size_m", "mesh.origin_m", "mesh.cell_shape", "mesh.distortion", "mesh.seed"}},
      {"channel", {"mesh.cells", "mesh.size_m", "mesh.origin_m", "mesh.cell_shape", "mesh.bump_height_m", "mesh.distortion", "mesh.seed"}},
      {"tmr_flat_plate", {"mesh.level", "mesh.span_m"}},
      {"delta_wing", {"mesh.level", "mesh.wing", "mesh.wall_spacing_m", "mesh.cells_scale", "mesh.outer_spacing_m",
                      "mesh.extent_c"}},
      {"background", {"mesh.level", "mesh.lower_m", "mesh.upper_m", "mesh.box_lower_m", "mesh.box_upper_m",
                      "mesh.box_spacing_m", "mesh.stretching", "mesh.per_side_patches"}},
      {"cgns", {"mesh.file"}},
  };
  return keys;
}

OptionTable make_table() {
  using T = OptionType;
  OptionTable t;
  // [mesh]
  t.declare(optional_option_spec("mesh.generator", T::choice, "",
                         "how the mesh is made: a built-in generator or a CGNS file (required unless the case has "
                         "[component.<name>] tables)",
                         {}, kGenerators));
  t.declare(option_spec("mesh.level", T::string, std::string("coarse"), "",
                "grid level: coarse, medium, fine (delta_wing, background: cells double per level); tmr_flat_plate "
                "also takes the TMR names 35x25, 69x49, 137x97, 273x193, 545x385 (coarse = 35x25, medium = 69x49, "
                "fine = 137x97)"));
  t.declare(optional_option_spec("mesh.file", T::string, "", "cgns: the mesh file (relative to the case file)"));
  t.declare(option_spec("mesh.cells", T::vector3, std::vector<double>{24, 1, 8}, "",
                "box, channel: cells in x, y, z (integers)", at_least(1)));
  t.declare(option_spec("mesh.size_m", T::vector3, std::vector<double>{3.0, 0.1, 1.0}, "m",
                "box, channel: extent in x, y, z", greater_than(0)));
  t.declare(option_spec("mesh.origin_m", T::vector3, std::vector<double>{0.0, 0.0, 0.0}, "m",
                "box, channel: the corner with the smallest x, y, z"));
  t.declare(option_spec("mesh.cell_shape", T::choice, std::string("hexa"), "",
                "box, channel: hexahedra, or each split into prisms, tetrahedra or pyramids", {},
                {"hexa", "prism", "tetra", "pyramid"}));
  t.declare(option_spec("mesh.bump_height_m", T::number, 0.05, "m",
                "channel: height of the smooth bump z = h sin^2(pi (x - L/3) / (L/3)) on the lower wall, "
                "middle third of the length L",
                at_least(0)));
  t.declare(option_spec("mesh.distortion", T::number, 0.0, "",
                "box, channel: random displacement of interior nodes, fraction of the local spacing",
                bounds_min_max(0.0, 0.3, false, true)));
  t.declare(option_spec("mesh.seed", T::integer, std::int64_t{1}, "", "box, channel: random seed of the distortion", at_least(0)));
  t.declare(option_spec("mesh.span_m", T::number, fo::TmrFlatPlateSpec{}.span, "m",
                "tmr_flat_plate: thickness of the one-cell-thick 2-D mesh in z", greater_than(0)));
  t.declare(option_spec("mesh.wing", T::choice, std::string("delta80_rounded"), "",
                "delta_wing: the preset (seed 002 80-deg wing with rounded or sharp edges; seeds 000/001 65-deg "
                "cropped delta with flaps)",
                {}, {"delta80_rounded", "delta80_sharp", "delta65"}));
  t.declare(optional_option_spec("mesh.wall_spacing_m", T::number, "m",
                         "delta_wing: first cell height at the coarse level (halved per level); default: the preset's",
                         greater_than(0)));
  t.declare(option_spec("mesh.cells_scale", T::number, 1.0, "",
                "delta_wing: multiplies every lattice cell count of the level (campaign grids below coarse; 0.75 "
                "gives ~0.4x the cells; wall spacing and clustering kept)",
                in_range(0.4, 1.0)));
  t.declare(optional_option_spec("mesh.outer_spacing_m", T::number, "m",
                                 "delta_wing: largest cell in the outer blocks at the coarse level (halved per level); "
                                 "the blocks get the cells it needs (default: none, the level's counts)",
                                 greater_than(0)));
  t.declare(optional_option_spec("mesh.extent_c", T::number_array, "",
                                 "delta_wing: outer box [upstream, downstream, lateral, vertical] in root chords "
                                 "(default: the preset's, [5, 8, 5, 5] for delta80)",
                                 greater_than(0)));
  const fo::BackgroundMeshSpec bg;
  t.declare(option_spec("mesh.lower_m", T::vector3, vec(bg.lower), "m", "background: lower corner of the far-field box"));
  t.declare(option_spec("mesh.upper_m", T::vector3, vec(bg.upper), "m", "background: upper corner of the far-field box"));
  t.declare(option_spec("mesh.box_lower_m", T::vector3, vec(bg.box_lower), "m", "background: lower corner of the refinement box"));
  t.declare(option_spec("mesh.box_upper_m", T::vector3, vec(bg.box_upper), "m", "background: upper corner of the refinement box"));
  t.declare(option_spec("mesh.box_spacing_m", T::number, bg.box_spacing, "m",
                "background: cell size in the refinement box at the coarse level", greater_than(0)));
  t.declare(option_spec("mesh.stretching", T::number, bg.stretching, "",
                "background: growth ratio of cells outside the refinement box", in_range(1.0, 2.0)));
  t.declare(option_spec("mesh.per_side_patches", T::boolean, bg.per_side_patches, "",
                "background: patches xmin ... zmax instead of one farfield patch"));

  // [flow]
  t.declare(option_spec("flow.mach", T::number, {}, "", "free-stream Mach number", greater_than(0)));
  t.declare(optional_option_spec("flow.reynolds", T::number, "",
                         "free-stream Reynolds number per reference.chord_m (required by navier_stokes and rans; "
                         "not used by euler)",
                         greater_than(0)));
  t.declare(option_spec("flow.temperature_K", T::number, 300.0, "K", "free-stream static temperature", greater_than(0)));
  t.declare(option_spec("flow.pressure_Pa", T::number, 101325.0, "Pa",
                "free-stream static pressure (euler; viscous models derive p = rho R T from the Reynolds number)",
                greater_than(0)));
  t.declare(option_spec("flow.alpha_deg", T::number, 0.0, "deg", "angle of attack", in_range(-90, 90)));
  t.declare(option_spec("flow.beta_deg", T::number, 0.0, "deg",
                "sideslip angle (positive: wind from starboard; free stream V (cos a cos b, -sin b, sin a cos b))",
                in_range(-90, 90)));
  t.declare(option_spec("flow.gamma", T::number, fo::Gas{}.gamma, "", "ratio of specific heats", bounds_min_max(1.0, 2.0, true, false)));
  t.declare(option_spec("flow.gas_constant", T::number, fo::Gas{}.gas_constant, "J/(kg K)", "specific gas constant", greater_than(0)));
  t.declare(option_spec("flow.prandtl", T::number, fo::Gas{}.prandtl, "", "laminar Prandtl number", greater_than(0)));

  // [model]
  t.declare(option_spec("model.equations", T::choice, std::string("euler"), "",
                "euler (inviscid), navier_stokes (laminar), rans (with model.turbulence)", {},
                {"euler", "navier_stokes", "rans"}));
  t.declare(option_spec("model.turbulence", T::choice, std::string("sa"), "",
                "rans: Spalart-Allmaras as TMR defines it (sa) or negative SA (sa_neg)", {}, {"sa", "sa_neg"}));
  const fo::TurbulenceOptions turb;
  t.declare(option_spec("model.farfield_viscosity_ratio", T::number, turb.farfield_viscosity_ratio, "",
                "rans: nu_tilde / nu in the free stream (TMR: 3 to 5)", greater_than(0)));
  t.declare(option_spec("model.ft2", T::boolean, turb.ft2, "", "rans, sa: keep the ft2 term (false = SA-noft2)"));

  // [numerics]
  const fo::SpatialOptions sp;
  t.declare(option_spec("numerics.flux", T::choice, sp.flux, "", "convective flux", {}, fo::convective_flux_names()));
  t.declare(option_spec("numerics.order", T::integer, std::int64_t{sp.order}, "", "spatial order (1 or 2, MUSCL)", in_range(1, 2)));
  t.declare(option_spec("numerics.limiter", T::boolean, sp.limiter, "", "Venkatakrishnan limiter (second order)"));
  t.declare(option_spec("numerics.limiter_k", T::number, sp.limiter_k, "", "limiter threshold K (0 = strict)", at_least(0)));
  t.declare(option_spec("numerics.first_order_iterations", T::integer, std::int64_t{0}, "",
                "start with this many first-order iterations (a robust start on hard cases), then continue at "
                "numerics.order from solver.cfl_start; the residual drop stays measured from the first iteration",
                in_range(0, 100000000)));
  t.declare(option_spec("numerics.gradient_stencil", T::choice, std::string("face"), "",
                "least-squares stencil: face neighbours, or every cell sharing a node (robust on tetrahedra)", {},
                {"face", "vertex"}));
  t.declare(option_spec("numerics.cell_gradient", T::choice, sp.cell_gradient, "",
                "cell gradients (reconstruction, viscous faces, limiter, turbulence model): linear (least squares over "
                "numerics.gradient_stencil; O(h) where the stencil is not symmetric about the centre, e.g. the vertex "
                "stencil of tetrahedra) or quadratic_fit (quadratic least squares over the same stencil, its boundary "
                "faces and symmetry-plane mirror images: O(h^2); what makes Navier-Stokes second order on tetrahedra, "
                "meant for them, no better than linear on hexahedra; cells without a well-conditioned fit keep linear)",
                {}, fo::cell_gradient_names()));
  t.declare(option_spec("numerics.viscous_face_gradient", T::choice, sp.viscous_face_gradient, "",
                "navier_stokes, rans: interior-face gradients of the viscous fluxes: average (the two cell gradients "
                "averaged, corrected along the centre-to-centre line; O(h) where the face centroid is off that line, "
                "i.e. on tetrahedra and prisms) or quadratic_fit (value and gradient at the face centroid by a "
                "face-centred quadratic least-squares fit: a second-order face flux, but alone not a second-order "
                "solution on tetrahedra, see numerics.cell_gradient; faces without a well-conditioned fit keep average)",
                {}, fo::viscous_face_gradient_names()));
  t.declare(option_spec("numerics.entropy_fix", T::number, sp.flux_options.entropy_fix, "",
                "roe: Harten's delta as a fraction of the sound speed", at_least(0)));
  t.declare(option_spec("numerics.low_mach", T::boolean, sp.flux_options.low_mach, "", "roe: Rieper's low-Mach correction"));
  t.declare(optional_option_spec("numerics.reference_mach", T::number, "",
                         "ausm+up: reference Mach number of the low-Mach scaling; default: flow.mach", greater_than(0)));

  // [solver]
  const fo::PseudoTimeOptions so;
  t.declare(option_spec("solver.cfl_start", T::number, so.cfl_start, "", "initial CFL number", greater_than(0)));
  t.declare(option_spec("solver.cfl_max", T::number, so.cfl_max, "", "largest CFL number", greater_than(0)));
  t.declare(option_spec("solver.cfl_growth", T::number, so.cfl_growth, "", "CFL factor per iteration with a falling residual", at_least(1)));
  t.declare(option_spec("solver.cfl_backoff", T::number, so.cfl_backoff, "", "CFL factor after a rejected update",
                bounds_min_max(0, 1, true, true)));
  t.declare(option_spec("solver.max_backoffs", T::integer, std::int64_t{so.max_backoffs}, "",
                "rejected updates in a row before the run stops as diverged", in_range(1, 1000)));
  t.declare(option_spec("solver.max_iterations", T::integer, std::int64_t{so.max_iterations}, "",
                "pseudo-time iterations (counted from the fresh start, also after --resume)", in_range(1, 100000000)));
  t.declare(option_spec("solver.residual_drop_orders", T::number, so.residual_drop_orders, "",
                "convergence: orders of magnitude the scaled residual must fall", greater_than(0)));
  t.declare(option_spec("solver.gmres_restart", T::integer, std::int64_t{so.gmres_restart}, "", "GMRES restart length", in_range(1, 1000)));
  t.declare(option_spec("solver.gmres_max_iterations", T::integer, std::int64_t{so.gmres_max_iterations}, "",
                "GMRES iterations per linear solve", in_range(1, 10000)));
  t.declare(option_spec("solver.gmres_tolerance", T::number, so.gmres_tolerance, "",
                "relative residual of each linear solve", bounds_min_max(0, 1, true, true)));
  t.declare(option_spec("solver.krylov_operator", T::choice, so.krylov_operator, "",
                "matrix_free (Newton-Krylov) or first_order (defect correction)", {}, {"matrix_free", "first_order"}));
  t.declare(option_spec("solver.sequencing_levels", T::integer, std::int64_t{0}, "",
                "grid sequencing (steady runs on generated meshes with levels: tmr_flat_plate, delta_wing, "
                "background): first solve on this many coarser levels of the same generator, coarsest first, each "
                "for solver.sequencing_iterations, each level starting from the one before (the containing coarse "
                "cell's state); 0 = start from the free stream", in_range(0, 4)));
  t.declare(option_spec("solver.sequencing_iterations", T::integer, std::int64_t{40}, "",
                "pseudo-time iterations on each coarser level of solver.sequencing_levels", in_range(1, 100000)));

  // [boundary.<patch>]
  t.declare(option_spec("boundary.*.kind", T::choice, {}, "",
                "condition on the mesh patch <name>; built-in generators give defaults (docs/commands/solve.md); "
                "empty: the planes of a one-cell-thick 2-D mesh (no flux through them, as OpenFOAM's empty; all "
                "faces normal to one axis and no free-stream velocity along it)", {},
                {"farfield", "slip_wall", "no_slip_wall", "symmetry", "overset", "empty"}));
  // the required default is never used for a pattern: its tables are optional
  // [reference]
  t.declare(optional_option_spec("reference.area_m2", T::number, "m^2",
                         "reference area S of the coefficients; default: the generator's (delta_wing: planform area; "
                         "tmr_flat_plate: plate area 2 m x span; else 1)",
                         greater_than(0)));
  t.declare(optional_option_spec("reference.span_m", T::number, "m",
                         "reference span b of Cl and Cn; default: the generator's (delta_wing: span; else 1)",
                         greater_than(0)));
  t.declare(optional_option_spec("reference.chord_m", T::number, "m",
                         "reference chord c of Cm and of the Reynolds number; default: the generator's (delta_wing: "
                         "root chord; else 1)",
                         greater_than(0)));
  t.declare(option_spec("reference.moment_center_m", T::vector3, std::vector<double>{0.0, 0.0, 0.0}, "m",
                "moment reference point, mesh axes"));

  // [output]
  t.declare(option_spec("output.directory", T::string, std::string("output"), "",
                "output folder, relative to the case file (solve --out overrides it)"));
  t.declare(option_spec("output.checkpoint_interval", T::integer, std::int64_t{100}, "",
                "write a checkpoint every N iterations (0 = only at the end)", at_least(0)));
  t.declare(option_spec("output.surface_csv", T::boolean, true, "", "write surface.csv (Cp, Cf, y+ per wall face)"));
  t.declare(option_spec("output.cgns", T::boolean, true, "", "write solution.cgns (volume and wall surface, for ParaView)"));
  t.declare(option_spec("output.progress_interval", T::integer, std::int64_t{10}, "",
                "print a progress line every N iterations (and the last; --quiet silences it)", at_least(1)));
  declare_unsteady_options(t);
  return t;
}

[[noreturn]] void fail_key(const SolveCase& c, const std::string& key, const std::string& message) {
  throw UsageError(c.options.where(key) + ": key '" + key + "': " + message);
}

int to_int(std::int64_t v) { return static_cast<int>(std::clamp<std::int64_t>(v, -2147483647, 2147483647)); }

std::array<int, 3> cells_of(const SolveCase& c) {
  const auto& v = c.options.numbers("mesh.cells");
  std::array<int, 3> n{};
  for (int k = 0; k < 3; ++k) {
    if (v[k] != std::floor(v[k]) || v[k] > 1e6) fail_key(c, "mesh.cells", "expected whole numbers <= 1e6, got " + std::to_string(v[k]));
    n[k] = static_cast<int>(v[k]);
  }
  return n;
}

fo::BlockCellShape shape_of(const std::string& name) {
  if (name == "prism") return fo::BlockCellShape::prism;
  if (name == "tetra") return fo::BlockCellShape::tetra;
  if (name == "pyramid") return fo::BlockCellShape::pyramid;
  return fo::BlockCellShape::hexa;
}

fo::MeshLevel level_of(const SolveCase& c) {
  const std::string& name = c.options.string("mesh.level");
  if (name == "coarse") return fo::MeshLevel::coarse;
  if (name == "medium") return fo::MeshLevel::medium;
  if (name == "fine") return fo::MeshLevel::fine;
  fail_key(c, "mesh.level", "expected coarse, medium or fine for generator '" + c.generator + "', got '" + name + "'");
}

std::string tmr_level_of(const SolveCase& c) {
  const std::string& name = c.options.string("mesh.level");
  if (name == "coarse") return "35x25";
  if (name == "medium") return "69x49";
  if (name == "fine") return "137x97";
  const auto levels = fo::tmr_flat_plate_levels();
  if (std::find(levels.begin(), levels.end(), name) == levels.end()) {
    std::string list = "coarse, medium, fine";
    for (const auto& l : levels) list += ", " + l;
    fail_key(c, "mesh.level", "expected one of " + list + " for generator 'tmr_flat_plate', got '" + name + "'");
  }
  return name;
}

// The names of the generator's levels, coarsest first, and the index of the case's own; empty when the
// mesh has no levels (box, channel, a file, components).
std::pair<std::vector<std::string>, int> level_ladder(const SolveCase& c) {
  if (c.generator == "tmr_flat_plate") {
    const std::vector<std::string> levels = fo::tmr_flat_plate_levels();
    const auto it = std::find(levels.begin(), levels.end(), tmr_level_of(c));
    return {levels, static_cast<int>(it - levels.begin())};
  }
  if (c.generator == "delta_wing" || c.generator == "background") {
    const std::vector<std::string> levels{"coarse", "medium", "fine"};
    return {levels, static_cast<int>(level_of(c))};
  }
  return {{}, -1};
}

int coarser_levels_available(const SolveCase& c) { return level_ladder(c).second; }

fo::DeltaWingSpec delta_spec_of(const SolveCase& c) {
  const std::string& wing = c.options.string("mesh.wing");
  fo::DeltaWingSpec spec = wing == "delta65" ? fo::delta65_spec() : fo::delta80_spec(wing == "delta80_sharp" ? "sharp" : "rounded");
  spec.level = level_of(c);
  apply_delta_wing_keys(c, "mesh.", spec);
  return spec;
}

}  // namespace

void apply_delta_wing_keys(const SolveCase& c, const std::string& prefix, fo::DeltaWingSpec& spec) {
  const ResolvedOptions& o = c.options;
  if (o.has(prefix + "wall_spacing_m")) spec.wall_spacing = o.number(prefix + "wall_spacing_m");
  if (o.has(prefix + "cells_scale")) spec.cells_scale = o.number(prefix + "cells_scale");
  if (o.has(prefix + "outer_spacing_m")) spec.outer_spacing = o.number(prefix + "outer_spacing_m");
  if (o.has(prefix + "extent_c")) {
    const std::vector<double> e = o.numbers(prefix + "extent_c");
    if (e.size() != 4)
      fail_key(c, prefix + "extent_c", "expected 4 numbers [upstream, downstream, lateral, vertical], got " + std::to_string(e.size()));
    spec.extent = {e[0], e[1], e[2], e[3]};
  }
}

namespace {

// Default condition of a generator's patch (empty: none).
std::string default_kind(const SolveCase& c, const std::string& patch) {
  const bool viscous = c.spatial.model == fo::FlowModel::navier_stokes;
  const std::string wall = viscous ? "no_slip_wall" : "slip_wall";
  if (c.generator == "box" || c.generator == "background") return "farfield";
  if (c.generator == "channel") {
    if (patch == "inlet" || patch == "outlet") return "farfield";
    if (patch == "lower" || patch == "upper") return wall;
    return "symmetry";
  }
  if (c.generator == "tmr_flat_plate") {
    if (patch == "plate") return wall;
    if (patch == "symmetry_ahead") return "symmetry";
    if (patch == "side_minus" || patch == "side_plus") return "empty";  // one cell thick: 2-D
    return "farfield";
  }
  if (c.generator == "delta_wing") return patch == "farfield" ? "farfield" : wall;
  return "";
}

void derive_free_stream(SolveCase& c) {
  const auto& o = c.options;
  FreeStream& f = c.free_stream;
  f.mach = o.number("flow.mach");
  f.temperature = o.number("flow.temperature_K");
  f.alpha = o.number("flow.alpha_deg") * kPi / 180.0;
  f.beta = o.number("flow.beta_deg") * kPi / 180.0;
  const double R = c.gas.gas_constant;
  const double sound = std::sqrt(c.gas.gamma * R * f.temperature);
  f.speed = f.mach * sound;
  f.viscosity = fo::laminar_viscosity(c.gas, f.temperature);
  const bool viscous = c.spatial.model == fo::FlowModel::navier_stokes;
  const std::string equations = o.string("model.equations");
  if (viscous) {
    if (!o.has("flow.reynolds"))
      throw UsageError(c.options.where("model.equations") + ": key 'flow.reynolds': required by model.equations = " +
                       equations + " (Reynolds number per reference.chord_m), missing in [flow]");
    if (o.given("flow.pressure_Pa"))
      fail_key(c, "flow.pressure_Pa",
               "not used by model.equations = " + equations + " (p = rho R T follows from flow.reynolds); remove it");
    c.options.erase("flow.pressure_Pa");  // derived, so the resolved case loads back
    f.reynolds = o.number("flow.reynolds");
    f.density = f.reynolds * f.viscosity / (f.speed * c.reference.chord);
    f.pressure = f.density * R * f.temperature;
  } else {
    if (o.has("flow.reynolds"))
      fail_key(c, "flow.reynolds", "not used by model.equations = euler (inviscid); remove it or choose navier_stokes or rans");
    f.pressure = o.number("flow.pressure_Pa");
    f.density = f.pressure / (R * f.temperature);
  }
  if (!(std::isfinite(f.density) && f.density > 0 && std::isfinite(f.pressure) && f.pressure > 0 && std::isfinite(f.speed)))
    throw UsageError(c.file.string() + ": [flow]: impossible free stream (density " + std::to_string(f.density) +
                     " kg/m^3, pressure " + std::to_string(f.pressure) + " Pa, speed " + std::to_string(f.speed) + " m/s)");
  const fo::Vec3 e = fo::free_stream_direction(f.alpha, f.beta);
  f.primitive = {f.density, f.speed * e[0], f.speed * e[1], f.speed * e[2], f.pressure};
}

}  // namespace

const OptionTable& solve_case_options() {
  static const OptionTable table = make_table();
  return table;
}

std::string case_file_reference() {
  static const char* const intro = R"md(# Case files (`wingrock mesh`, `wingrock solve`)

<!-- Generated by `wingrock solve --list-options` from apps/wingrock/solve_case.cpp; do not edit by hand
     (tests/apps/solve_command_test.cpp fails when this file differs from the generated text). -->

A case file is TOML. Every option below is declared once in the code with its type, default, unit and
constraint; loading checks them all and an error names the file, the line, the key and what was expected
(an unknown key suggests the closest valid one). The resolved case — every option with its value or its
default, and the boundary condition of every mesh patch — is stored in every output (`case.toml` in the
output folder, the checkpoint, the CGNS solution, the comment header of the surface CSV, the JSON summary).

Types: `number` (integers accepted), `integer`, `string`, `bool`, `choice` (a string, one of the names),
`vector3` (an array of 3 numbers), `number array`. "(none)" marks an option without a default that may be
left out; **required** one that must be given.

Mesh axes: x downstream, y starboard, z up (docs/conventions.md). The free stream points along
(cos a cos b, -sin b, sin a cos b). Viscous models take the density from the Reynolds number:
rho = Re mu(T) / (V c_ref), V = M sqrt(gamma R T), mu by Sutherland's law, p = rho R T.

Quick example (examples/fullorder/channel-euler/case.toml):

```toml
[mesh]
generator = "channel"
cells = [24, 1, 8]

[flow]
mach = 0.5
```
)md";
  const std::map<std::string, std::string> sections = {
      {"mesh", "Which mesh, and the parameters of its generator. A key that the chosen generator does not read "
               "is an error. Patches and their default conditions: box `xmin` ... `zmax` (farfield); channel "
               "`inlet`, `outlet` (farfield), `lower`, `upper` (walls), `side_minus`, `side_plus` (symmetry); "
               "tmr_flat_plate `inflow`, `outflow`, `top` (farfield), `symmetry_ahead` (symmetry), `side_minus`, "
               "`side_plus` (empty: 2-D), `plate` (wall); delta_wing `wing`, `flap_port`, `flap_starboard` "
               "(walls), `farfield`; background `farfield` (or `xmin` ... `zmax`); cgns: none (every patch "
               "needs a [boundary.<patch>] table). Walls are slip_wall for euler, no_slip_wall otherwise."},
      {"flow", "Free-stream conditions."},
      {"model", "Equations and turbulence model."},
      {"numerics", "Spatial discretisation (fullorder/flow_residual.hpp, convective_flux.hpp)."},
      {"solver", "Implicit pseudo-time stepping (fullorder/pseudo_time_solver.hpp)."},
      {"boundary.<name>", "One table per mesh patch, e.g. `[boundary.lower]` with `kind = \"slip_wall\"`."},
      {"reference", "Reference quantities of the force and moment coefficients (fullorder/forces.hpp)."},
      {"output", "What `solve` writes into the output folder."},
  };
  std::map<std::string, std::string> all = sections;
  add_unsteady_section_intros(all);
  return intro + solve_case_options().markdown(all);
}

namespace {

// Maps the loaded options onto the library structs and checks what the types and bounds cannot.
SolveCase finish_case(SolveCase c) {
  const ResolvedOptions& o = c.options;
  const bool components = !o.names_of("component.*.generator").empty();
  if (components) {
    for (const auto& [key, e] : o.entries())
      if (e.line > 0 && key.rfind("mesh.", 0) == 0)
        fail_key(c, key, "an overset case takes its grids from the [component.<name>] tables, not from [mesh]");
    for (const auto& [generator, keys] : generator_keys())
      for (const auto& key : keys) c.options.erase(key);
    c.options.erase("mesh.level");
  } else if (!o.has("mesh.generator")) {
    throw UsageError(c.file.string() + ": missing required key 'mesh.generator' (choice: how the mesh is made: a "
                     "built-in generator or a CGNS file; or [component.<name>] tables for an overset case)");
  }
  c.generator = components ? std::string("components") : o.string("mesh.generator");
  const auto& used = generator_keys();
  for (const auto& [generator, keys] : used)
    for (const auto& key : keys)
      if (!components && generator != c.generator && o.given(key) && !used.at(c.generator).count(key))
        fail_key(c, key, "not used by mesh.generator = \"" + c.generator + "\" (used by " + [&] {
                   std::string names;
                   for (const auto& [g, k] : used)
                     if (k.count(key)) names += (names.empty() ? "" : ", ") + g;
                   return names;
                 }() + ")");
  for (const auto& [generator, keys] : used)
    for (const auto& key : keys)
      if (!components && !used.at(c.generator).count(key) && c.options.has(key)) c.options.erase(key);  // other generators
  if (c.generator == "cgns" && !o.has("mesh.file"))
    fail_key(c, "mesh.generator", "generator 'cgns' needs mesh.file (the CGNS mesh, relative to the case file)");

  c.gas.gamma = o.number("flow.gamma");
  c.gas.gas_constant = o.number("flow.gas_constant");
  c.gas.prandtl = o.number("flow.prandtl");

  const std::string equations = o.string("model.equations");
  c.spatial.model = equations == "euler" ? fo::FlowModel::euler : fo::FlowModel::navier_stokes;
  c.turbulent = equations == "rans";
  for (const char* key : {"model.turbulence", "model.farfield_viscosity_ratio", "model.ft2"})
    if (!c.turbulent && o.given(key)) fail_key(c, key, "used only by model.equations = \"rans\" (this case: \"" + equations + "\")");
  c.turbulence_model = o.string("model.turbulence");
  c.turbulence.farfield_viscosity_ratio = o.number("model.farfield_viscosity_ratio");
  c.turbulence.ft2 = o.boolean("model.ft2");
  if (!c.turbulent)
    for (const char* key : {"model.turbulence", "model.farfield_viscosity_ratio", "model.ft2"}) c.options.erase(key);
  if (const auto problem = c.turbulence.validate(); !problem.empty()) throw UsageError(c.file.string() + ": [model]: " + problem);

  c.spatial.flux = o.string("numerics.flux");
  c.spatial.order = to_int(o.integer("numerics.order"));
  c.spatial.limiter = o.boolean("numerics.limiter");
  c.first_order_iterations = to_int(o.integer("numerics.first_order_iterations"));
  if (c.spatial.order == 1 && c.first_order_iterations > 0)
    fail_key(c, "numerics.first_order_iterations", "needs numerics.order = 2 (the whole run is first order)");
  c.spatial.limiter_k = o.number("numerics.limiter_k");
  c.spatial.gradient_stencil = o.string("numerics.gradient_stencil") == "vertex" ? fo::GradientStencil::vertex : fo::GradientStencil::face;
  c.spatial.cell_gradient = o.string("numerics.cell_gradient");
  c.spatial.viscous_face_gradient = o.string("numerics.viscous_face_gradient");
  if (c.spatial.model == fo::FlowModel::euler) {
    if (o.given("numerics.viscous_face_gradient"))
      fail_key(c, "numerics.viscous_face_gradient", "used only by model.equations = \"navier_stokes\" or \"rans\" (this case: \"euler\")");
    c.options.erase("numerics.viscous_face_gradient");
  }
  c.spatial.flux_options.entropy_fix = o.number("numerics.entropy_fix");
  c.spatial.flux_options.low_mach = o.boolean("numerics.low_mach");
  c.spatial.flux_options.reference_mach =
      o.has("numerics.reference_mach") ? o.number("numerics.reference_mach") : std::min(1.0, o.number("flow.mach"));
  if (const auto problem = c.spatial.validate(); !problem.empty()) throw UsageError(c.file.string() + ": [numerics]: " + problem);
  for (const char* key : {"numerics.entropy_fix", "numerics.low_mach"})
    if (c.spatial.flux != "roe") {
      if (o.given(key)) fail_key(c, key, "used only by numerics.flux = \"roe\" (this case: \"" + c.spatial.flux + "\")");
      c.options.erase(key);
    }
  if (c.spatial.flux == "roe" && o.given("numerics.reference_mach"))
    fail_key(c, "numerics.reference_mach", "used only by numerics.flux = \"ausm+up\"");

  c.solver.cfl_start = o.number("solver.cfl_start");
  c.solver.cfl_max = o.number("solver.cfl_max");
  c.solver.cfl_growth = o.number("solver.cfl_growth");
  c.solver.cfl_backoff = o.number("solver.cfl_backoff");
  c.solver.max_backoffs = to_int(o.integer("solver.max_backoffs"));
  c.solver.max_iterations = to_int(o.integer("solver.max_iterations"));
  c.solver.residual_drop_orders = o.number("solver.residual_drop_orders");
  c.solver.gmres_restart = to_int(o.integer("solver.gmres_restart"));
  c.solver.gmres_max_iterations = to_int(o.integer("solver.gmres_max_iterations"));
  c.solver.gmres_tolerance = o.number("solver.gmres_tolerance");
  c.solver.krylov_operator = o.string("solver.krylov_operator");
  if (const auto problem = c.solver.validate(); !problem.empty()) throw UsageError(c.file.string() + ": [solver]: " + problem);
  c.sequencing_levels = to_int(o.integer("solver.sequencing_levels"));
  c.sequencing_iterations = to_int(o.integer("solver.sequencing_iterations"));
  if (c.sequencing_levels > 0) {
    const int available = coarser_levels_available(c);
    if (available < 0)
      fail_key(c, "solver.sequencing_levels", "grid sequencing needs a generated mesh with levels (mesh.generator = "
                                              "tmr_flat_plate, delta_wing or background), got '" + c.generator + "'");
    if (c.sequencing_levels > available)
      fail_key(c, "solver.sequencing_levels", "mesh.level '" + o.string("mesh.level") + "' has " +
                                              std::to_string(available) + " coarser level(s), asked for " +
                                              std::to_string(c.sequencing_levels));
  }

  // Reference quantities: given, else the generator's.
  double area = 1.0, span = 1.0, chord = 1.0;
  if (c.generator == "delta_wing") {
    const fo::DeltaWingSpec spec = delta_spec_of(c);
    area = spec.planform_area();
    span = spec.span;
    chord = spec.root_chord;
  } else if (c.generator == "tmr_flat_plate") {
    area = 2.0 * o.number("mesh.span_m");
  } else if (components) {  // the first delta_wing component's wing
    for (const auto& name : o.names_of("component.*.generator"))
      if (o.string("component." + name + ".generator") == "delta_wing") {
        const std::string key = "component." + name + ".wing";
        const std::string wing = o.has(key) ? o.string(key) : std::string("delta80_rounded");
        const fo::DeltaWingSpec spec =
            wing == "delta65" ? fo::delta65_spec() : fo::delta80_spec(wing == "delta80_sharp" ? "sharp" : "rounded");
        area = spec.planform_area();
        span = spec.span;
        chord = spec.root_chord;
        break;
      }
  }
  if (!o.has("reference.area_m2")) c.options.set("reference.area_m2", area);
  if (!o.has("reference.span_m")) c.options.set("reference.span_m", span);
  if (!o.has("reference.chord_m")) c.options.set("reference.chord_m", chord);
  c.reference.area = o.number("reference.area_m2");
  c.reference.span = o.number("reference.span_m");
  c.reference.chord = o.number("reference.chord_m");
  c.reference.moment_center = vec3(o.numbers("reference.moment_center_m"));

  derive_free_stream(c);
  c.reference.alpha = c.free_stream.alpha;
  c.reference.beta = c.free_stream.beta;
  if (const auto problem = c.reference.validate(); !problem.empty()) throw UsageError(c.file.string() + ": [reference]: " + problem);

  const std::filesystem::path out = o.string("output.directory");
  if (out.empty()) fail_key(c, "output.directory", "expected a folder name, got an empty string");
  c.output_directory = out.is_absolute() ? out : c.directory / out;
  c.checkpoint_interval = to_int(o.integer("output.checkpoint_interval"));
  c.progress_interval = to_int(o.integer("output.progress_interval"));
  c.write_surface_csv = o.boolean("output.surface_csv");
  c.write_cgns = o.boolean("output.cgns");
  finish_unsteady_case(c);
  if (c.unsteady.enabled && c.sequencing_levels > 0)
    fail_key(c, "solver.sequencing_levels", "applies to steady runs only (this case has a [time] table)");
  return c;
}

}  // namespace

SolveCase load_solve_case_text(const std::string& text, const std::string& source_name,
                               const std::filesystem::path& directory) {
  SolveCase c;
  c.file = source_name;
  c.directory = directory;
  try {
    c.options = solve_case_options().load_string(text, source_name);
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
  return finish_case(std::move(c));
}

SolveCase load_solve_case(const std::filesystem::path& file) {
  SolveCase c;
  c.file = file;
  c.directory = file.parent_path();
  try {
    c.options = solve_case_options().load_file(file);
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
  return finish_case(std::move(c));
}

fo::Mesh build_case_mesh(SolveCase& c) {
  const ResolvedOptions& o = c.options;
  if (c.generator == "components") {  // the merged component meshes (unsteady_case.hpp)
    std::vector<fo::ComponentMesh> parts;
    for (auto& comp : build_unsteady_components(c)) parts.push_back({comp.name, std::move(comp.mesh)});
    return fo::CompositeMesh(std::move(parts)).mesh();
  }
  try {
    if (c.generator == "box" || c.generator == "channel") {
      const auto n = cells_of(c);
      const fo::Vec3 size = vec3(o.numbers("mesh.size_m"));
      const fo::Vec3 origin = vec3(o.numbers("mesh.origin_m"));
      fo::BlockMeshSpec spec;
      spec.ni = n[0];
      spec.nj = n[1];
      spec.nk = n[2];
      spec.shape = shape_of(o.string("mesh.cell_shape"));
      if (c.generator == "box") {
        spec.patch_names = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
        spec.map = [size, origin](double x, double y, double z) {
          return fo::Vec3{origin[0] + size[0] * x, origin[1] + size[1] * y, origin[2] + size[2] * z};
        };
      } else {
        const double h = o.number("mesh.bump_height_m");
        if (!(h < 0.5 * size[2])) fail_key(c, "mesh.bump_height_m", "expected < half the channel height (mesh.size_m[2] / 2)");
        spec.patch_names = {"inlet", "outlet", "side_minus", "side_plus", "lower", "upper"};
        spec.map = [size, origin, h](double x, double y, double z) {
          const double s = 3.0 * x - 1.0;  // bump over the middle third
          const double bump = s > 0.0 && s < 1.0 ? h * std::pow(std::sin(kPi * s), 2) : 0.0;
          return fo::Vec3{origin[0] + size[0] * x, origin[1] + size[1] * y, origin[2] + bump + (size[2] - bump) * z};
        };
      }
      if (const auto problem = spec.validate(); !problem.empty()) throw UsageError(c.file.string() + ": [mesh]: " + problem);
      fo::Mesh mesh = fo::block_mesh(spec);
      if (const double d = o.number("mesh.distortion"); d > 0.0)
        fo::distort_block_interior(spec, mesh, d, static_cast<std::uint64_t>(o.integer("mesh.seed")));
      return mesh;
    }
    if (c.generator == "tmr_flat_plate") {
      fo::TmrFlatPlateSpec spec;
      spec.level = tmr_level_of(c);
      spec.span = o.number("mesh.span_m");
      if (const auto problem = spec.validate(); !problem.empty()) throw UsageError(c.file.string() + ": [mesh]: " + problem);
      return fo::tmr_flat_plate_mesh(spec);
    }
    if (c.generator == "delta_wing") {
      const fo::DeltaWingSpec spec = delta_spec_of(c);
      if (const auto problem = spec.validate(); !problem.empty()) throw UsageError(c.file.string() + ": [mesh]: " + problem);
      return fo::delta_wing_mesh(spec);
    }
    if (c.generator == "background") {
      fo::BackgroundMeshSpec spec;
      spec.lower = vec3(o.numbers("mesh.lower_m"));
      spec.upper = vec3(o.numbers("mesh.upper_m"));
      spec.box_lower = vec3(o.numbers("mesh.box_lower_m"));
      spec.box_upper = vec3(o.numbers("mesh.box_upper_m"));
      spec.box_spacing = o.number("mesh.box_spacing_m");
      spec.stretching = o.number("mesh.stretching");
      spec.per_side_patches = o.boolean("mesh.per_side_patches");
      spec.level = level_of(c);
      if (const auto problem = spec.validate(); !problem.empty()) throw UsageError(c.file.string() + ": [mesh]: " + problem);
      return fo::background_mesh(spec);
    }
    // cgns
    std::filesystem::path path = o.string("mesh.file");
    if (path.is_relative()) path = c.directory / path;
    std::error_code error;
    if (!std::filesystem::exists(path, error))
      fail_key(c, "mesh.file", "mesh file '" + path.string() + "' not found");
    try {
      return fo::read_cgns(path);
    } catch (const fo::MeshError& e) {
      throw UsageError(c.options.where("mesh.file") + ": key 'mesh.file': " + e.what());
    }
  } catch (const fo::MeshError& e) {
    throw UsageError(c.options.where("mesh.generator") + ": mesh generator '" + c.generator + "': " + e.what());
  }
}

std::pair<std::string, fo::Mesh> build_coarser_case_mesh(const SolveCase& c, int coarser) {
  const auto [levels, own] = level_ladder(c);
  if (own < 0 || coarser < 1 || coarser > own)
    throw std::invalid_argument("build_coarser_case_mesh: no level " + std::to_string(coarser) + " below the case's");
  SolveCase level = c;
  const std::string name = levels[static_cast<std::size_t>(own - coarser)];
  level.options.set("mesh.level", name, false);
  return {name, build_case_mesh(level)};
}

void resolve_boundaries(SolveCase& c, const fo::Mesh& mesh) {
  std::vector<std::string> patches;
  for (const auto& p : mesh.patches()) patches.push_back(p.name);
  resolve_boundaries(c, patches);
}

void resolve_boundaries(SolveCase& c, const std::vector<std::string>& patches) {
  auto list = [&] {
    std::string names;
    for (const auto& p : patches) names += (names.empty() ? "" : ", ") + p;
    return names;
  };
  for (const auto& name : c.options.names_of("boundary.*.kind"))
    if (std::find(patches.begin(), patches.end(), name) == patches.end()) {
      std::string hint;
      std::size_t best = std::string::npos;
      for (const auto& p : patches)
        if (const auto d = edit_distance(name, p); d < best && d <= 3) {
          best = d;
          hint = " (did you mean '" + p + "'?)";
        }
      throw UsageError(c.options.where("boundary." + name + ".kind") + ": table [boundary." + name +
                       "]: the mesh has no patch '" + name + "'" + hint + "; its patches: " + list());
    }
  c.boundaries.clear();
  for (const auto& patch : patches) {
    const std::string key = "boundary." + patch + ".kind";
    if (!c.options.has(key)) {
      const std::string kind = c.generator == "components" ? default_component_kind(c, patch) : default_kind(c, patch);
      if (kind.empty())
        throw UsageError(c.file.string() + ": no boundary condition for mesh patch '" + patch + "': add [boundary." +
                         patch + "] with kind = farfield, slip_wall, no_slip_wall or symmetry (patches: " + list() + ")");
      c.options.set(key, kind);
    }
    fo::PatchBoundary b;
    b.patch = patch;
    b.kind = *fo::parse_boundary_kind(c.options.string(key));
    if (b.kind == fo::BoundaryKind::no_slip_wall && c.spatial.model == fo::FlowModel::euler)
      fail_key(c, key, "no_slip_wall needs a viscous model (model.equations = navier_stokes or rans); use slip_wall for euler");
    c.boundaries.push_back(b);
  }
}

std::vector<std::size_t> wall_patches(const SolveCase& c) {
  std::vector<std::size_t> walls;
  for (std::size_t i = 0; i < c.boundaries.size(); ++i)
    if (c.boundaries[i].kind == fo::BoundaryKind::slip_wall || c.boundaries[i].kind == fo::BoundaryKind::no_slip_wall)
      walls.push_back(i);
  return walls;
}

}  // namespace wingrock::cli
