// wingrock mesh: a box case gives the exact cell count, volumes and orthogonality of a uniform Cartesian
// grid, every patch with its condition, a CGNS file that reads back (with the resolved case inside) and an
// OpenFOAM polyMesh with wall/symmetry types; an inverted cell in a CGNS mesh, a file that is not CGNS, a
// missing file and a CGNS patch without a condition exit 2 with one line naming the file and the problem;
// a delta_wing [mesh] takes its outer box and outer-cell cap from the case.

#include "wingrock/mesh_command.hpp"

#include <cgnslib.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "cli_test_support.hpp"
#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/openfoam_mesh.hpp"

using namespace wingrock::cli::testing;
namespace fo = wingrock::fullorder;
namespace fs = std::filesystem;

namespace {

// Two hexahedra side by side in x on the nodes (i, j, k), i in 0..2, j, k in 0..1; the second one's node
// order is upside down (top face first), so its volume is negative. All ten outer quads in section "walls".
void write_two_hexa_cgns(const std::string& path, bool flip_second) {
  auto node = [](int i, int j, int k) { return static_cast<cgsize_t>(1 + i + 3 * (j + 2 * k)); };
  std::vector<double> x, y, z;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) {
        x.push_back(i);
        y.push_back(j);
        z.push_back(k);
      }
  std::vector<cgsize_t> hexa;
  for (int i0 = 0; i0 < 2; ++i0) {
    const std::array<cgsize_t, 4> bottom{node(i0, 0, 0), node(i0 + 1, 0, 0), node(i0 + 1, 1, 0), node(i0, 1, 0)};
    const std::array<cgsize_t, 4> top{node(i0, 0, 1), node(i0 + 1, 0, 1), node(i0 + 1, 1, 1), node(i0, 1, 1)};
    const bool flip = flip_second && i0 == 1;
    for (auto n : flip ? top : bottom) hexa.push_back(n);
    for (auto n : flip ? bottom : top) hexa.push_back(n);
  }
  std::vector<cgsize_t> quads;
  auto quad = [&](cgsize_t a, cgsize_t b, cgsize_t c, cgsize_t d) { quads.insert(quads.end(), {a, b, c, d}); };
  for (int i : {0, 2}) quad(node(i, 0, 0), node(i, 1, 0), node(i, 1, 1), node(i, 0, 1));
  for (int i0 = 0; i0 < 2; ++i0) {
    for (int j : {0, 1}) quad(node(i0, j, 0), node(i0 + 1, j, 0), node(i0 + 1, j, 1), node(i0, j, 1));
    for (int k : {0, 1}) quad(node(i0, 0, k), node(i0 + 1, 0, k), node(i0 + 1, 1, k), node(i0, 1, k));
  }
  int fn = 0, base = 0, zone = 0, coord = 0, section = 0;
  ASSERT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK) << cg_get_error();
  ASSERT_EQ(cg_base_write(fn, "Base", 3, 3, &base), CG_OK);
  cgsize_t size[3] = {12, 2, 0};
  ASSERT_EQ(cg_zone_write(fn, base, "Zone", size, CGNS_ENUMV(Unstructured), &zone), CG_OK);
  ASSERT_EQ(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), "CoordinateX", x.data(), &coord), CG_OK);
  ASSERT_EQ(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), "CoordinateY", y.data(), &coord), CG_OK);
  ASSERT_EQ(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), "CoordinateZ", z.data(), &coord), CG_OK);
  ASSERT_EQ(cg_section_write(fn, base, zone, "cells", CGNS_ENUMV(HEXA_8), 1, 2, 0, hexa.data(), &section), CG_OK);
  ASSERT_EQ(cg_section_write(fn, base, zone, "walls", CGNS_ENUMV(QUAD_4), 3, 12, 0, quads.data(), &section), CG_OK);
  ASSERT_EQ(cg_close(fn), CG_OK);
}

const char* const kCgnsCase = R"([mesh]
generator = "cgns"
file = "two.cgns"

[flow]
mach = 0.3

[boundary.walls]
kind = "slip_wall"
)";

}  // namespace

TEST(Mesh, BoxReportsExactGeometryAndWritesCgnsWithTheCase) {
  TempDir dir("mesh_box");
  const std::string case_file = dir.write("case.toml", R"([mesh]
generator = "box"
cells = [4, 2, 3]
size_m = [1.0, 0.5, 0.5]

[flow]
mach = 0.3

[boundary.zmin]
kind = "slip_wall"
[boundary.ymin]
kind = "symmetry"
)");
  const RunResult r = run({"mesh", case_file, "--out", dir / "box.cgns", "--json", dir / "m.json", "--openfoam", dir / "foam", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto j = read_json(dir / "m.json");
  EXPECT_EQ(j["cells"], 24);
  // Uniform grid: every cell (1/4) (0.5/2) (0.5/3) m^3, neighbours equal, faces orthogonal (exact to round-off).
  const double volume = 0.25 * 0.25 * (0.5 / 3.0);
  EXPECT_NEAR(j["quality"]["min_volume_m3"]["value"].get<double>(), volume, 1e-15);
  EXPECT_NEAR(j["quality"]["max_volume_m3"]["value"].get<double>(), volume, 1e-15);
  EXPECT_NEAR(j["quality"]["max_volume_ratio"]["value"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["quality"]["max_non_orthogonality_deg"]["value"].get<double>(), 0.0, 1e-6);
  ASSERT_EQ(j["patches"].size(), 6u);
  std::map<std::string, std::string> kinds;
  for (const auto& p : j["patches"]) kinds[p["name"]] = p["kind"];
  EXPECT_EQ(kinds["zmin"], "slip_wall");
  EXPECT_EQ(kinds["ymin"], "symmetry");
  EXPECT_EQ(kinds["xmax"], "farfield");  // the box generator's default
  EXPECT_EQ(j["patches"][0]["faces"], 2 * 3);  // xmin: nj x nk faces

  const fo::Mesh back = fo::read_cgns(dir / "box.cgns");
  EXPECT_EQ(back.num_cells(), 24);
  const std::string resolved = fo::read_cgns_solution(dir / "box.cgns").resolved_case;
  EXPECT_EQ(resolved, j["case"].get<std::string>());
  EXPECT_NE(resolved.find("[boundary.xmax]\nkind = \"farfield\""), std::string::npos) << resolved;

  const fo::OpenFoamPolyMesh foam = fo::read_openfoam_polymesh(dir / "foam");
  std::map<std::string, std::string> types;
  for (const auto& p : foam.patches) types[p.name] = p.type;
  EXPECT_EQ(types["zmin"], "wall");
  EXPECT_EQ(types["ymin"], "symmetry");
  EXPECT_EQ(types["xmin"], "patch");
  EXPECT_NE(r.out.find("24 cells"), std::string::npos) << r.out;
}

TEST(Mesh, CgnsMeshReadsWithItsPatches) {
  TempDir dir("mesh_cgns_ok");
  write_two_hexa_cgns(dir / "two.cgns", false);
  const std::string case_file = dir.write("case.toml", kCgnsCase);
  const RunResult r = run({"mesh", case_file, "--out", dir / "copy.cgns", "--json", dir / "m.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = read_json(dir / "m.json");
  EXPECT_EQ(j["cells"], 2);
  EXPECT_NEAR(j["quality"]["min_volume_m3"]["value"].get<double>(), 1.0, 1e-14);  // unit cubes
  ASSERT_EQ(j["patches"].size(), 1u);
  EXPECT_EQ(j["patches"][0]["faces"], 10);
}

TEST(Mesh, InvertedCellInACgnsMeshIsABadInput) {
  TempDir dir("mesh_inverted");
  write_two_hexa_cgns(dir / "two.cgns", true);
  const std::string case_file = dir.write("case.toml", kCgnsCase);
  const RunResult r = run({"mesh", case_file, "--out", dir / "copy.cgns", "-q"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("wingrock: error: " + case_file + ":3: key 'mesh.file': ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("cell 1"), std::string::npos) << r.err;  // the second cell (0-based), by name
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "copy.cgns"));
}

TEST(Mesh, CorruptMissingAndUncoveredCgnsMeshes) {
  TempDir dir("mesh_corrupt");
  dir.write("two.cgns", "this is not a CGNS file\n");
  const std::string case_file = dir.write("case.toml", kCgnsCase);
  RunResult r = run({"mesh", case_file, "-q"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("key 'mesh.file': "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("two.cgns"), std::string::npos) << r.err;

  fs::remove(dir / "two.cgns");
  r = run({"mesh", case_file, "-q"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("key 'mesh.file': mesh file '" + (dir / "two.cgns") + "' not found"), std::string::npos) << r.err;

  write_two_hexa_cgns(dir / "two.cgns", false);
  std::string no_bc = kCgnsCase;
  no_bc.erase(no_bc.find("[boundary.walls]"));
  const std::string case2 = dir.write("case2.toml", no_bc);
  r = run({"mesh", case2, "-q"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no boundary condition for mesh patch 'walls': add [boundary.walls]"), std::string::npos) << r.err;
}

// [mesh] delta_wing takes the near-body keys of [component.*]: the outer box in root chords and the cap on
// the outer cells. The program's grid is the library's grid of the same spec (nodes to round-off), its
// far-field box is the given extent, and a malformed extent exits 2 naming the key.
TEST(Mesh, DeltaWingExtentAndOuterSpacingReachTheGrid) {
  TempDir dir("mesh_delta_extent");
  const std::string case_file = dir.write("case.toml", R"([mesh]
generator = "delta_wing"
wing = "delta80_sharp"
cells_scale = 0.5
extent_c = [0.5, 1.0, 0.6, 0.7]
outer_spacing_m = 0.1

[flow]
mach = 0.2
)");
  const RunResult r = run({"mesh", case_file, "--out", dir / "wing.cgns", "--json", dir / "m.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  fo::DeltaWingSpec spec = fo::delta80_spec("sharp");
  spec.cells_scale = 0.5;
  spec.extent = {0.5, 1.0, 0.6, 0.7};
  spec.outer_spacing = 0.1;
  const fo::Mesh expected = fo::delta_wing_mesh(spec);
  const fo::Mesh back = fo::read_cgns(dir / "wing.cgns");
  ASSERT_EQ(back.num_cells(), expected.num_cells());
  EXPECT_EQ(read_json(dir / "m.json")["cells"], expected.num_cells());
  fo::DeltaWingSpec uncapped = spec;
  uncapped.outer_spacing = 0.0;
  EXPECT_GT(expected.num_cells(), fo::delta_wing_mesh(uncapped).num_cells());  // the cap added cells
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& x : back.nodes())
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], x[d]);
      hi[d] = std::max(hi[d], x[d]);
    }
  const double c = spec.root_chord;
  EXPECT_NEAR(lo[0], -0.5 * c, 1e-12);
  EXPECT_NEAR(hi[0], c + 1.0 * c, 1e-12);
  EXPECT_NEAR(hi[1], 0.6 * c, 1e-12);
  EXPECT_NEAR(hi[2], 0.7 * c, 1e-9);

  const std::string bad = dir.write("bad.toml", "[mesh]\ngenerator = \"delta_wing\"\nextent_c = [1.0, 4.0, 1.0]\n[flow]\nmach = 0.2\n");
  const RunResult e = run({"mesh", bad, "--out", dir / "bad.cgns", "-q"});
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("bad.toml:3: key 'mesh.extent_c': expected 4 numbers"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(dir / "bad.cgns"));
}
