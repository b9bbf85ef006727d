#include "wingrock/fullorder/block_sparse_matrix.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"

namespace wingrock::fullorder {
namespace {

void fill_random(BlockSparseMatrix& a, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Index r = 0; r < a.block_rows(); ++r)
    for (Index k = a.row_offsets()[static_cast<std::size_t>(r)]; k < a.row_offsets()[static_cast<std::size_t>(r) + 1]; ++k) {
      FlowBlock b;
      for (double& v : b) v = u(rng);
      a.add(k, b, 1.0);
    }
  for (Index r = 0; r < a.block_rows(); ++r) a.add_to_diagonal(r, 12.0);  // diagonally dominant
}

// On a chain of cells the pattern is block tridiagonal: ILU(0) has no dropped fill and is the exact LU,
// so (LU)^-1 b solves A x = b to round-off (reference: the residual A x - b = 0).
TEST(BlockIlu0, ExactOnAPatternWithoutFill) {
  BlockMeshSpec spec;
  spec.ni = 7;
  const Mesh mesh = block_mesh(spec);
  BlockSparseMatrix a(mesh);
  fill_random(a, 3);
  BlockIlu0 ilu;
  ilu.factorize(a);
  std::vector<double> b(static_cast<std::size_t>(5 * a.block_rows())), x(b.size()), ax(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::sin(1.0 + i);
  ilu.solve(b, x);
  a.multiply(x, ax);
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(ax[i], b[i], 1e-12);
}

// The pattern is the cell adjacency: diagonal + face neighbours, sorted; multiply matches a dense product.
TEST(BlockSparseMatrix, PatternAndProduct) {
  BlockMeshSpec spec;
  spec.ni = 3;
  spec.nj = 2;
  spec.nk = 2;
  const Mesh mesh = block_mesh(spec);
  BlockSparseMatrix a(mesh);
  EXPECT_EQ(a.columns().size(), static_cast<std::size_t>(mesh.num_cells() + 2 * mesh.num_interior_faces()));
  EXPECT_EQ(a.find(0, 11), -1);
  fill_random(a, 5);
  const int n = 5 * a.block_rows();
  std::vector<double> dense(static_cast<std::size_t>(n * n), 0.0);
  for (Index r = 0; r < a.block_rows(); ++r)
    for (Index k = a.row_offsets()[static_cast<std::size_t>(r)]; k < a.row_offsets()[static_cast<std::size_t>(r) + 1]; ++k) {
      const Index c = a.columns()[static_cast<std::size_t>(k)];
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
          dense[static_cast<std::size_t>((5 * r + i) * n + 5 * c + j)] = a.block(k)[static_cast<std::size_t>(5 * i + j)];
    }
  std::vector<double> x(static_cast<std::size_t>(n)), y(x.size());
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = std::cos(0.3 * i);
  a.multiply(x, y);
  for (int i = 0; i < n; ++i) {
    double ref = 0.0;
    for (int j = 0; j < n; ++j) ref += dense[static_cast<std::size_t>(i * n + j)] * x[static_cast<std::size_t>(j)];
    EXPECT_NEAR(y[static_cast<std::size_t>(i)], ref, 1e-12);
  }
}

}  // namespace
}  // namespace wingrock::fullorder
