#pragma once
// The case file of `wingrock mesh` and `wingrock solve` (TOML, docs/case-file.md): its options, declared
// once in solve_case_options() (the reference docs/case-file.md is generated from that list), loaded and
// checked into a SolveCase that maps onto the library structs (mesh generator specs, Gas, the free stream,
// SpatialOptions, PseudoTimeOptions, boundary conditions per patch, ForceReference), each of which is also
// checked by its own validate().
//
// Free stream (mesh axes x downstream, y starboard, z up; docs/conventions.md): the direction is
// fullorder::free_stream_direction(alpha, beta); V = M c(T), c = sqrt(gamma R T). Viscous models take
// rho = Re mu(T) / (V L) with mu Sutherland's law and L = reference.chord_m (so "reynolds" is per
// reference chord; the TMR flat plate uses chord_m = 1, i.e. Re per metre), and p = rho R T; Euler takes
// p = flow.pressure_Pa and rho = p / (R T).
//
// Errors are UsageError (exit 2) with one line naming the file (and line where the key was set), the key
// and what was expected.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wingrock/fullorder/boundary_conditions.hpp"
#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/flow_residual.hpp"
#include "wingrock/fullorder/forces.hpp"
#include "wingrock/fullorder/gas.hpp"
#include "wingrock/fullorder/mesh.hpp"
#include "wingrock/fullorder/pseudo_time_solver.hpp"
#include "wingrock/fullorder/turbulence_model.hpp"
#include "wingrock/option_table.hpp"
#include "wingrock/unsteady_case.hpp"

namespace wingrock::cli {

// Every option of a case file (static; outlives every ResolvedOptions loaded from it).
const OptionTable& solve_case_options();
// docs/case-file.md: the generated reference (what `wingrock solve --list-options` prints).
std::string case_file_reference();

struct FreeStream {
  double mach = 0.0;
  double temperature = 300.0;  // K
  double pressure = 0.0;       // Pa
  double density = 0.0;        // kg/m^3
  double speed = 0.0;          // m/s
  double viscosity = 0.0;      // Pa s (laminar, at the free-stream temperature)
  double reynolds = 0.0;       // per reference chord (0 for Euler unless given)
  double alpha = 0.0, beta = 0.0;  // rad
  fullorder::FlowVector primitive{};  // (rho, u, v, w, p) in mesh axes
};

struct SolveCase {
  std::filesystem::path file;      // the case file as given
  std::filesystem::path directory; // relative paths in the case are relative to this
  ResolvedOptions options;         // every option, defaults included (mesh defaults added by resolve_boundaries)

  std::string generator;           // mesh.generator; "components" for an overset case ([component.<name>])
  fullorder::Gas gas;
  FreeStream free_stream;
  bool turbulent = false;          // model.equations = "rans"
  std::string turbulence_model;    // "sa" | "sa_neg"
  fullorder::TurbulenceOptions turbulence;
  fullorder::SpatialOptions spatial;
  int first_order_iterations = 0;  // numerics.first_order_iterations
  fullorder::PseudoTimeOptions solver;
  int sequencing_levels = 0;       // solver.sequencing_levels (steady only)
  int sequencing_iterations = 40;  // solver.sequencing_iterations
  fullorder::ForceReference reference;  // alpha, beta of the free stream
  std::vector<fullorder::PatchBoundary> boundaries;  // by mesh patch, after resolve_boundaries()

  std::filesystem::path output_directory;
  int checkpoint_interval = 0;     // iterations; 0 = only at the end
  int progress_interval = 10;      // iterations
  bool write_surface_csv = true;
  bool write_cgns = true;

  UnsteadyCase unsteady;           // [time], [component.*], [motion.*], [overset] (unsteady_case.hpp)

  // The resolved case (TOML), stored in every output.
  std::string resolved_toml() const { return options.to_toml(); }
};

// Loads and checks a case file. Throws UsageError.
SolveCase load_solve_case(const std::filesystem::path& file);
// The same from text (tests); `source_name` plays the file's role in messages, `directory` resolves paths.
SolveCase load_solve_case_text(const std::string& text, const std::string& source_name,
                               const std::filesystem::path& directory);

// Builds the mesh the [mesh] section describes. Throws UsageError naming the case file and key for a bad
// generator setting, and the mesh file and cell for a corrupt or inverted CGNS mesh.
fullorder::Mesh build_case_mesh(SolveCase& c);
// The case's generated mesh `coarser` levels below its own (grid sequencing, solver.sequencing_levels),
// with the level's name ("69x49", "coarse", ...). Throws std::invalid_argument when there is no such level.
std::pair<std::string, fullorder::Mesh> build_coarser_case_mesh(const SolveCase& c, int coarser);

// One boundary condition per mesh patch: [boundary.<patch>] tables, else the generator's default for that
// patch; records the defaults in c.options (so the resolved case names every patch's condition). Throws
// UsageError for a patch with no condition (listing the patches) or a table naming no patch of the mesh.
void resolve_boundaries(SolveCase& c, const fullorder::Mesh& mesh);
// The same for a list of patch names (the composite patches "<component>/<patch>" of an overset case).
void resolve_boundaries(SolveCase& c, const std::vector<std::string>& patches);

// The delta_wing lattice keys under `prefix` ("mesh." or "component.<name>."): wall_spacing_m, cells_scale,
// outer_spacing_m, extent_c, each applied to `spec` when the case has it (spec keeps its value otherwise).
// Throws UsageError naming the key for an extent_c that is not 4 numbers.
void apply_delta_wing_keys(const SolveCase& c, const std::string& prefix, fullorder::DeltaWingSpec& spec);

// Indices of the wall patches (slip_wall, no_slip_wall) of c.boundaries: where forces are integrated.
std::vector<std::size_t> wall_patches(const SolveCase& c);

}  // namespace wingrock::cli
