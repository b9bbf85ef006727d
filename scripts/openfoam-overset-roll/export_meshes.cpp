// Writes the meshes of the OpenFOAM overset roll reference (scripts/openfoam-overset-roll.sh) as OpenFOAM
// polyMeshes, built by the wingrock library so that both codes run on the same cells:
//   OUT/nearbody/constant/polyMesh    delta80 sharp wing (delta_wing_mesh.hpp) with a small outer extent;
//                                     patches "wing" (wall) and "farfield" (patch; the script renames it
//                                     "overset" and gives it OpenFOAM's overset type)
//   OUT/background/constant/polyMesh  Cartesian background (background_mesh.hpp); patch "farfield"
//   OUT/single/constant/polyMesh      (with --single) the delta80 sharp wing with the preset's large extent,
//                                     for the rigid whole-mesh roll
//
//   export_overset_roll_meshes OUT [--level coarse] [--extent UP,DOWN,LAT,VERT]
//       [--bg-lower X,Y,Z] [--bg-upper X,Y,Z] [--bg-box-lower X,Y,Z] [--bg-box-upper X,Y,Z]
//       [--bg-spacing H] [--bg-stretching Q] [--single]
// Extents in root chords (delta_wing_mesh.hpp OuterExtent), background corners and spacing in metres (mesh
// axes: x downstream from the apex, y starboard, z up). One line per mesh on stdout: cells, faces, and the
// size of the near-body grid's outer cells (cube root of the volume of the cells on its farfield patch),
// which the background spacing should match near the overset boundary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "wingrock/fullorder/background_mesh.hpp"
#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/openfoam_mesh.hpp"

namespace {

using namespace wingrock::fullorder;

std::vector<double> numbers(const std::string& option, const std::string& text, std::size_t count) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(std::stod(item));
  if (values.size() != count)
    throw std::invalid_argument(option + ": expected " + std::to_string(count) + " comma-separated numbers, got '" +
                                text + "'");
  return values;
}

Vec3 vec3(const std::string& option, const std::string& text) {
  const auto v = numbers(option, text, 3);
  return Vec3{v[0], v[1], v[2]};
}

void report(const char* name, const Mesh& mesh) {
  std::printf("%-10s %8d cells %9d faces", name, static_cast<int>(mesh.num_cells()), static_cast<int>(mesh.num_faces()));
  const std::size_t far = mesh.patch_index("farfield");
  const auto& patch = mesh.patches()[far];
  double lo = 1e300, hi = 0.0;
  for (Index f = patch.first_face; f < patch.first_face + patch.num_faces; ++f) {
    const double h = std::cbrt(mesh.cell_volumes()[static_cast<std::size_t>(mesh.face_owner(f))]);
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  std::printf("  farfield cells %.4g..%.4g m\n", lo, hi);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: export_overset_roll_meshes OUT [--level L] [--extent UP,DOWN,LAT,VERT] [--bg-lower X,Y,Z] "
                 "[--bg-upper X,Y,Z] [--bg-box-lower X,Y,Z] [--bg-box-upper X,Y,Z] [--bg-spacing H] "
                 "[--bg-stretching Q] [--single]\n";
    return 2;
  }
  try {
    const std::string out = argv[1];
    DeltaWingSpec wing = delta80_spec("sharp");
    // The near-body grid's extent (root chords): 0.27 m ahead of the apex, 0.38 m behind the trailing
    // edge, 0.38 m to the sides (0.19 m beyond the tips), 0.33 m above and below; 102 112 cells at coarse.
    OuterExtent extent{0.25, 0.35, 0.35, 0.3};
    // The comparison's background: far field 4-6 m (10-15 spans) from the wing, a refinement box holding
    // the near-body grid at any roll angle within +-10 deg, with cells (0.07 m) as large as the near-body
    // grid's largest outer cells, growing by 1.3 outside: 50 592 cells at the coarse level.
    BackgroundMeshSpec bg;
    bg.lower = Vec3{-4.0, -3.0, -3.0};
    bg.upper = Vec3{6.0, 3.0, 3.0};
    bg.box_lower = Vec3{-0.45, -0.5, -0.45};
    bg.box_upper = Vec3{1.65, 0.5, 0.45};
    bg.box_spacing = 0.07;
    bg.stretching = 1.3;
    bool single = false;
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + ": missing value");
        return argv[++i];
      };
      if (a == "--level") {
        wing.level = parse_mesh_level(value());
      } else if (a == "--extent") {
        const auto e = numbers(a, value(), 4);
        extent = OuterExtent{e[0], e[1], e[2], e[3]};
      } else if (a == "--bg-lower") {
        bg.lower = vec3(a, value());
      } else if (a == "--bg-upper") {
        bg.upper = vec3(a, value());
      } else if (a == "--bg-box-lower") {
        bg.box_lower = vec3(a, value());
      } else if (a == "--bg-box-upper") {
        bg.box_upper = vec3(a, value());
      } else if (a == "--bg-spacing") {
        bg.box_spacing = std::stod(value());
      } else if (a == "--bg-stretching") {
        bg.stretching = std::stod(value());
      } else if (a == "--single") {
        single = true;
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
    bg.level = wing.level;

    if (single) {
      const DeltaWingSpec large = wing;  // the preset's extent
      if (const auto problem = large.validate(); !problem.empty()) throw std::invalid_argument(problem);
      const Mesh mesh = delta_wing_mesh(large);
      write_openfoam_polymesh(out + "/single", mesh, {{"wing", OpenFoamPatchType::wall}});
      report("single", mesh);
    }
    wing.extent = extent;
    if (const auto problem = wing.validate(); !problem.empty()) throw std::invalid_argument("near-body grid: " + problem);
    if (const auto problem = bg.validate(); !problem.empty()) throw std::invalid_argument("background: " + problem);
    const Mesh nearbody = delta_wing_mesh(wing);
    write_openfoam_polymesh(out + "/nearbody", nearbody, {{"wing", OpenFoamPatchType::wall}});
    report("nearbody", nearbody);
    const Mesh background = background_mesh(bg);
    write_openfoam_polymesh(out + "/background", background);
    report("background", background);
  } catch (const std::exception& e) {
    std::cerr << "export_overset_roll_meshes: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
