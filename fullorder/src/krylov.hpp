#pragma once
// Eigen's (unsupported) restarted GMRES on the implicit operator, matrix-free: the operator (any
// y = A x, e.g. the block-sparse first-order Jacobian or a Jacobian-vector product by finite differences
// of the residual) and the block-ILU(0) preconditioner are wrapped in the interfaces Eigen's iterative
// solvers expect (the "matrix-free solvers" pattern of the Eigen documentation).

#include <functional>

#include <unsupported/Eigen/IterativeSolvers>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "wingrock/fullorder/block_sparse_matrix.hpp"

namespace wingrock::fullorder::detail {
class BlockOperator;
}

namespace Eigen::internal {
template <>
struct traits<wingrock::fullorder::detail::BlockOperator> : public traits<Eigen::SparseMatrix<double>> {};
}  // namespace Eigen::internal

namespace wingrock::fullorder::detail {

class BlockOperator : public Eigen::EigenBase<BlockOperator> {
 public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic, IsRowMajor = false };

  using Apply = std::function<void(std::span<const double>, std::span<double>)>;
  BlockOperator(Eigen::Index rows, Apply apply) : rows_(rows), apply_(std::move(apply)) {}
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return rows(); }
  template <typename Rhs>
  Eigen::Product<BlockOperator, Rhs, Eigen::AliasFreeProduct> operator*(const Eigen::MatrixBase<Rhs>& x) const {
    return Eigen::Product<BlockOperator, Rhs, Eigen::AliasFreeProduct>(*this, x.derived());
  }
  void apply(std::span<const double> x, std::span<double> y) const { apply_(x, y); }

 private:
  Eigen::Index rows_;
  Apply apply_;
};

// Preconditioner interface of Eigen's iterative solvers around BlockIlu0 (already factorised).
class BlockIluPreconditioner {
 public:
  using StorageIndex = int;
  BlockIluPreconditioner() = default;
  template <typename MatType>
  explicit BlockIluPreconditioner(const MatType&) {}
  template <typename MatType>
  BlockIluPreconditioner& analyzePattern(const MatType&) { return *this; }
  template <typename MatType>
  BlockIluPreconditioner& factorize(const MatType&) { return *this; }
  template <typename MatType>
  BlockIluPreconditioner& compute(const MatType&) { return *this; }
  void set(const BlockIlu0* ilu) { ilu_ = ilu; }
  template <typename Rhs>
  Eigen::VectorXd solve(const Rhs& b) const {
    const Eigen::VectorXd rhs = b;
    Eigen::VectorXd x(rhs.size());
    ilu_->solve({rhs.data(), static_cast<std::size_t>(rhs.size())}, {x.data(), static_cast<std::size_t>(x.size())});
    return x;
  }
  Eigen::ComputationInfo info() { return Eigen::Success; }

 private:
  const BlockIlu0* ilu_ = nullptr;
};

}  // namespace wingrock::fullorder::detail

namespace Eigen::internal {
template <typename Rhs>
struct generic_product_impl<wingrock::fullorder::detail::BlockOperator, Rhs, SparseShape, DenseShape, GemvProduct>
    : generic_product_impl_base<wingrock::fullorder::detail::BlockOperator, Rhs,
                                generic_product_impl<wingrock::fullorder::detail::BlockOperator, Rhs>> {
  using Scalar = typename Product<wingrock::fullorder::detail::BlockOperator, Rhs>::Scalar;
  template <typename Dest>
  static void scaleAndAddTo(Dest& dst, const wingrock::fullorder::detail::BlockOperator& lhs, const Rhs& rhs,
                            const Scalar& alpha) {
    const Eigen::VectorXd x = rhs;
    Eigen::VectorXd y(x.size());
    lhs.apply({x.data(), static_cast<std::size_t>(x.size())}, {y.data(), static_cast<std::size_t>(y.size())});
    dst += alpha * y;
  }
};
}  // namespace Eigen::internal
