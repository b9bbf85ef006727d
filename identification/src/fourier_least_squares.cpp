#include "fourier_least_squares.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace wingrock::identification::detail {

LinearLeastSquares solve_least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::string& what) {
  const Eigen::Index n = x.rows(), p = x.cols();
  if (y.size() != n) throw std::invalid_argument(what + ": design and data differ in length");
  if (n < p)
    throw std::invalid_argument(what + ": " + std::to_string(n) + " samples for " + std::to_string(p) + " coefficients");
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  qr.setThreshold(1e-12);
  if (qr.rank() < p)
    throw std::invalid_argument(what + ": the design is rank deficient (rank " + std::to_string(qr.rank()) + " of " +
                                std::to_string(p) + "); the samples do not determine every coefficient");
  LinearLeastSquares out;
  out.coefficients = qr.solve(y);
  out.residuals = y - x * out.coefficients;
  out.ssr = out.residuals.squaredNorm();
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(p, p).template triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inverse =
      r.template triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd permuted = r_inverse * r_inverse.transpose();
  const auto& perm = qr.colsPermutation();
  out.xtx_inverse = perm * permuted * perm.transpose();
  return out;
}

Eigen::MatrixXd white_covariance(const LinearLeastSquares& fit, std::size_t rows) {
  const auto p = static_cast<std::size_t>(fit.coefficients.size());
  if (rows <= p)
    return Eigen::MatrixXd::Constant(fit.xtx_inverse.rows(), fit.xtx_inverse.cols(),
                                     std::numeric_limits<double>::quiet_NaN());
  return fit.ssr / static_cast<double>(rows - p) * fit.xtx_inverse;
}

Eigen::MatrixXd newey_west_covariance(const Eigen::MatrixXd& x, const LinearLeastSquares& fit, std::size_t max_lag) {
  const Eigen::Index n = x.rows(), p = x.cols();
  if (n <= p) return Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::quiet_NaN());
  // Scores u_t = x_t e_t, stored one per column for contiguous access.
  const Eigen::MatrixXd u = (x.array().colwise() * fit.residuals.array()).matrix().transpose();
  Eigen::MatrixXd s = u * u.transpose();
  const Eigen::Index lags = std::min<Eigen::Index>(static_cast<Eigen::Index>(max_lag), n - 1);
  for (Eigen::Index l = 1; l <= lags; ++l) {
    const double w = 1.0 - static_cast<double>(l) / static_cast<double>(lags + 1);
    const Eigen::MatrixXd gamma = u.rightCols(n - l) * u.leftCols(n - l).transpose();
    s.noalias() += w * (gamma + gamma.transpose());
  }
  const double dof = static_cast<double>(n) / static_cast<double>(n - p);
  return dof * fit.xtx_inverse * s * fit.xtx_inverse;
}

}  // namespace wingrock::identification::detail
