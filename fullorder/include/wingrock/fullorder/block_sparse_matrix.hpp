#pragma once
// BlockSparseMatrix: a square matrix of 5 x 5 blocks with the sparsity of the mesh's cell adjacency
// (the diagonal block of each cell and one block per face neighbour), in block CSR with sorted columns
// — the layout of the implicit flow operator. Block ILU(0) on the same pattern serves as the
// preconditioner of the Krylov solver (SU2's and FUN3D's standard choice).

#include <span>
#include <vector>

#include "wingrock/fullorder/gas.hpp"
#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

using FlowBlock = std::array<double, kFlowVariables * kFlowVariables>;  // row-major 5 x 5

class BlockSparseMatrix {
 public:
  explicit BlockSparseMatrix(const Mesh& mesh);

  Index block_rows() const { return static_cast<Index>(row_offsets_.size()) - 1; }
  void set_zero();
  // Position of block (row, col) in the value array; -1 when outside the pattern.
  Index find(Index row, Index col) const;
  Index diagonal(Index row) const { return diagonal_[static_cast<std::size_t>(row)]; }
  // Adds s * block to entry (row, col); the entry must exist in the pattern.
  void add(Index position, const FlowBlock& block, double s);
  void add_to_diagonal(Index row, double value);  // value * I

  // y = A x, x and y of length 5 * block_rows().
  void multiply(std::span<const double> x, std::span<double> y) const;

  std::span<const Index> row_offsets() const { return row_offsets_; }
  std::span<const Index> columns() const { return columns_; }
  FlowBlock& block(Index position) { return values_[static_cast<std::size_t>(position)]; }
  const FlowBlock& block(Index position) const { return values_[static_cast<std::size_t>(position)]; }

 private:
  std::vector<Index> row_offsets_, columns_, diagonal_;
  std::vector<FlowBlock> values_;
};

// Block ILU(0) of a BlockSparseMatrix: factors on the matrix's own pattern, diagonal blocks inverted.
class BlockIlu0 {
 public:
  // Throws std::domain_error naming the row if a pivot block is singular.
  void factorize(const BlockSparseMatrix& a);
  // x = (LU)^-1 b.
  void solve(std::span<const double> b, std::span<double> x) const;

 private:
  BlockSparseMatrix const* pattern_ = nullptr;
  std::vector<FlowBlock> lu_;        // L (unit diagonal, strictly lower) and U (upper), per pattern entry
  std::vector<FlowBlock> inverse_;   // inverted diagonal blocks of U
};

}  // namespace wingrock::fullorder
