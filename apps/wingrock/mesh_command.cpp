#include "wingrock/mesh_command.hpp"

#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "wingrock/cli.hpp"
#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/fullorder/mesh_quality.hpp"
#include "wingrock/fullorder/openfoam_mesh.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/progress.hpp"
#include "wingrock/provenance.hpp"
#include "wingrock/solve_case.hpp"

namespace wingrock::cli {

namespace fo = wingrock::fullorder;
namespace fs = std::filesystem;
using nlohmann::json;

CLI::App* add_mesh_command(CLI::App& app, MeshSettings& s) {
  CLI::App* cmd = app.add_subcommand(
      "mesh", "Build the mesh of a case file (docs/case-file.md), report its quality and write it as CGNS");
  cmd->add_option("CASE", s.case_file, "case file (TOML)")->required();
  cmd->add_option("--out", s.out, "CGNS file to write (default: <output.directory>/mesh.cgns), replaced atomically");
  cmd->add_option("--json", s.json, "write the summary (cells, patches with their conditions, quality) to this file");
  cmd->add_option("--openfoam", s.openfoam, "also write the mesh as an OpenFOAM polyMesh into DIR/constant/polyMesh");
  return cmd;
}

namespace {

json extreme(const fo::QualityExtreme& e) {
  return json{{"value", e.value}, {"where", e.where}, {"location", {e.location[0], e.location[1], e.location[2]}}};
}

fo::OpenFoamPatchType openfoam_type(fo::BoundaryKind kind) {
  switch (kind) {
    case fo::BoundaryKind::slip_wall:
    case fo::BoundaryKind::no_slip_wall: return fo::OpenFoamPatchType::wall;
    case fo::BoundaryKind::symmetry: return fo::OpenFoamPatchType::symmetry;
    case fo::BoundaryKind::empty: return fo::OpenFoamPatchType::empty;
    default: return fo::OpenFoamPatchType::patch;
  }
}

}  // namespace

int run_mesh(const MeshSettings& s, const CommandContext& context) {
  SolveCase c = load_solve_case(s.case_file);
  const fs::path out = s.out.empty() ? c.output_directory / "mesh.cgns" : fs::path(s.out);
  if (std::error_code error; fs::is_directory(out, error))  // its folder is created when missing
    throw UsageError((s.out.empty() ? std::string("output.directory") : std::string("--out")) + ": '" + out.string() +
                     "' is a directory, expected a file");
  if (!s.json.empty()) check_output_file(s.json, "--json");
  if (!s.openfoam.empty()) check_output_folder(s.openfoam, "--openfoam");
  Progress progress(context.err, context.quiet, "mesh");
  progress.message("building the " + c.generator + " mesh");

  const fo::Mesh mesh = build_case_mesh(c);
  resolve_boundaries(c, mesh);
  const fo::MeshQuality quality = fo::assess_mesh_quality(mesh);
  const std::string resolved = c.resolved_toml();

  json patches = json::array();
  for (std::size_t i = 0; i < mesh.patches().size(); ++i)
    patches.push_back({{"name", mesh.patches()[i].name},
                       {"faces", mesh.patches()[i].num_faces},
                       {"kind", std::string(fo::to_string(c.boundaries[i].kind))}});
  json summary;
  summary["cells"] = mesh.num_cells();
  summary["faces"] = mesh.num_faces();
  summary["nodes"] = mesh.num_nodes();
  summary["boundary_faces"] = quality.boundary_faces;
  summary["patches"] = patches;
  summary["quality"] = {{"min_volume_m3", extreme(quality.min_volume)},
                        {"max_volume_m3", extreme(quality.max_volume)},
                        {"max_volume_ratio", extreme(quality.max_volume_ratio)},
                        {"max_non_orthogonality_deg", extreme(quality.max_non_orthogonality_deg)},
                        {"mean_non_orthogonality_deg", quality.mean_non_orthogonality_deg},
                        {"max_skewness", extreme(quality.max_skewness)}};
  summary["cgns"] = out.string();
  if (!s.openfoam.empty()) summary["openfoam"] = s.openfoam;
  summary["case_file"] = s.case_file;
  summary["case"] = resolved;
  summary["command"] = "mesh";
  summary["command_line"] = context.command_line;
  summary["wingrock_version"] = WINGROCK_VERSION;

  fs::create_directories(out.has_parent_path() ? out.parent_path() : fs::path("."));
  fo::write_cgns_solution(out, mesh, {}, {}, {}, resolved);
  if (!s.openfoam.empty()) {
    std::map<std::string, fo::OpenFoamPatchType> types;
    for (const auto& b : c.boundaries) types[b.patch] = openfoam_type(b.kind);
    fo::write_openfoam_polymesh(s.openfoam, mesh, types);
  }
  if (!s.json.empty()) write_text_atomically(s.json, dump_json(summary));

  context.out << "mesh: " << mesh.num_cells() << " cells, " << mesh.num_faces() << " faces, " << mesh.num_nodes()
              << " nodes\n";
  for (std::size_t i = 0; i < mesh.patches().size(); ++i) {
    char line[256];
    std::snprintf(line, sizeof line, "  patch %-20s %8d faces  %s\n", mesh.patches()[i].name.c_str(),
                  mesh.patches()[i].num_faces, std::string(fo::to_string(c.boundaries[i].kind)).c_str());
    context.out << line;
  }
  context.out << quality.summary();
  if (!quality.summary().empty() && quality.summary().back() != '\n') context.out << "\n";
  context.out << "wrote " << out.string() << (s.openfoam.empty() ? "" : " and " + s.openfoam + "/constant/polyMesh") << "\n";
  return kExitSuccess;
}

}  // namespace wingrock::cli
