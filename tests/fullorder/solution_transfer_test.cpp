// locate_donor_cells / transfer_cells (grid sequencing). References: on nested lattices the donor of a fine
// cell is the coarse cell whose index is half of its own (exact, checked cell by cell); on tetrahedra and
// distorted cells the donor contains the target centroid; points outside the source are counted.
#include <cmath>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/solution_transfer.hpp"
#include "wingrock/fullorder/tmr_flat_plate_mesh.hpp"

namespace wingrock::fullorder {
namespace {

BlockMeshSpec stretched_box(int n, BlockCellShape shape = BlockCellShape::hexa) {
  BlockMeshSpec s;
  s.ni = s.nj = s.nk = n;
  s.shape = shape;
  // Strong wall clustering in y (cells of aspect ratio ~50 at the wall), as in a boundary layer: the
  // nearest centroid is then often not the containing cell.
  s.map = [](double x, double y, double z) { return Vec3{2.0 * x, std::pow(y, 3.0), 0.5 * z}; };
  return s;
}

TEST(SolutionTransfer, NestedHexLatticeGetsTheParentCell) {
  const Mesh coarse = block_mesh(stretched_box(6)), fine = block_mesh(stretched_box(12));
  const CellTransfer t = locate_donor_cells(coarse, fine);
  EXPECT_EQ(t.outside, 0);
  // block_mesh numbers hexahedra i + ni (j + nj k).
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i) {
        const Index f = i + 12 * (j + 12 * k), c = i / 2 + 6 * (j / 2 + 6 * (k / 2));
        ASSERT_EQ(t.donor[static_cast<std::size_t>(f)], c) << "fine cell " << i << "," << j << "," << k;
      }
  std::vector<double> id(static_cast<std::size_t>(coarse.num_cells()));
  for (std::size_t c = 0; c < id.size(); ++c) id[c] = static_cast<double>(c);
  const std::vector<double> moved = transfer_cells<double>(t, id);
  ASSERT_EQ(moved.size(), static_cast<std::size_t>(fine.num_cells()));
  EXPECT_EQ(moved[static_cast<std::size_t>(11 + 12 * (11 + 12 * 11))], static_cast<double>(5 + 6 * (5 + 6 * 5)));
}

TEST(SolutionTransfer, DonorContainsTheCentroidOnDistortedTetrahedra) {
  BlockMeshSpec cs = stretched_box(5, BlockCellShape::tetra);
  cs.map = [](double x, double y, double z) { return Vec3{x, y, z}; };
  Mesh coarse = block_mesh(cs);
  distort_block_interior(cs, coarse, 0.2, 7);
  BlockMeshSpec fs = cs;
  fs.ni = fs.nj = fs.nk = 9;
  const Mesh fine = block_mesh(fs);
  const CellTransfer t = locate_donor_cells(coarse, fine, 16);
  EXPECT_EQ(t.outside, 0);
  // Independent check of containment: the donor's barycentric coordinates of the target centroid.
  for (Index c = 0; c < fine.num_cells(); ++c) {
    const Vec3& x = fine.cell_centroids()[static_cast<std::size_t>(c)];
    const Index d = t.donor[static_cast<std::size_t>(c)];
    double worst = 0.0;
    for (Index f : coarse.cell_faces(d)) {
      const Vec3& s = coarse.face_area_vectors()[static_cast<std::size_t>(f)];
      const Vec3& xf = coarse.face_centroids()[static_cast<std::size_t>(f)];
      const double sign = coarse.face_owner(f) == d ? 1.0 : -1.0;
      worst = std::max(worst, sign * ((x[0] - xf[0]) * s[0] + (x[1] - xf[1]) * s[1] + (x[2] - xf[2]) * s[2]));
    }
    ASSERT_LE(worst, 1e-12) << "target cell " << c;
  }
}

TEST(SolutionTransfer, TargetCellsOutsideTheSourceAreCounted) {
  BlockMeshSpec small = stretched_box(4), big = stretched_box(8);
  small.map = [](double x, double y, double z) { return Vec3{x, y, z}; };
  big.map = [](double x, double y, double z) { return Vec3{2.0 * x, y, z}; };  // twice as long in x
  const CellTransfer t = locate_donor_cells(block_mesh(small), block_mesh(big));
  EXPECT_EQ(t.outside, 8 * 8 * 4);  // the half with x > 1
}

TEST(SolutionTransfer, TmrLevelsNest) {
  TmrFlatPlateSpec a, b;
  a.level = "35x25";
  b.level = "69x49";
  const Mesh coarse = tmr_flat_plate_mesh(a), fine = tmr_flat_plate_mesh(b);
  const CellTransfer t = locate_donor_cells(coarse, fine);
  EXPECT_EQ(t.outside, 0);
  EXPECT_EQ(t.donor.size(), static_cast<std::size_t>(fine.num_cells()));
}

}  // namespace
}  // namespace wingrock::fullorder
