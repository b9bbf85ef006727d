// Continuation of periodic orbits by orthogonal collocation (AUTO-07p's discretisation):
// unknowns z = [u_0 .. u_{N-1}; T; lambda_p] with u_i the node values of the piecewise polynomial on
// [0, 1] (N = NTST m + 1 nodes, m + 1 equidistant nodes per interval, ends shared), equations
//   h_j-scaled collocation at the Gauss points:  sum_l D(k,l) u_{jm+l} - h_j T f(u(g_jk), lambda) = 0,
//   periodicity u_0 - u_{N-1} = 0, integral phase condition  int <u - u_ref, u_ref'> ds = 0,
//   and the pseudo-arclength condition <<z - z_0, t_0>> = ds in the integral L2 product (as AUTO).
// Newton's linear systems are solved by condensation of the interior nodes and block elimination of the
// reduced periodic chain (colloc_linear_algebra.hpp); Floquet multipliers come from the condensed
// collocation Jacobian (per-interval transfer matrices), as AUTO's FLOWKM.

#include "wingrock/dynamics/periodic_orbits.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "colloc_linear_algebra.hpp"
#include "collocation_mesh.hpp"

namespace wingrock::dynamics {
namespace {

using collocation::Basis;

// Weights of the period and of the parameter in the arclength product (AUTO's THL, default 1).
constexpr double kPeriodWeight = 1.0;
constexpr double kParameterWeight = 1.0;
// Mesh adaptation every this many accepted steps (AUTO's IAD = 3).
constexpr int kAdaptEvery = 3;
// Newton iterations with a fresh Jacobian before chord iterations (AUTO's NWTN).
constexpr int kFullNewton = 3;
// Largest distance (relative max-norm) from the point of the last factorisation at which the Floquet
// multipliers are taken from its condensed blocks; the error in the multipliers is of this order.
constexpr double kCondensedDrift = 1e-8;
// Step halvings allowed in one Newton solve when a step raises the residual.
constexpr int kMaxHalvings = 30;

// WINGROCK_DEBUG_CYCLES=1 in the environment prints every Newton iteration and step to stderr.
bool debug_enabled() {
  static const bool enabled = [] {
    const char* value = std::getenv("WINGROCK_DEBUG_CYCLES");
    return value != nullptr && value[0] != '\0' && value[0] != '0';
  }();
  return enabled;
}

struct Point {
  Vector z;        // [nodes; T; lambda_p]
  Vector tangent;  // unit in the arclength product
  Eigen::VectorXcd multipliers;
};

class CollocationProblem {
 public:
  CollocationProblem(const DynamicalSystem& system, ConstVectorRef lambda, int parameter_index, int intervals,
                     int degree)
      : system_(system),
        lambda_(lambda),
        p_(parameter_index),
        n_(system.dimension()),
        ntst_(intervals),
        m_(degree),
        basis_(collocation::make_basis(degree)) {
    mesh_.resize(ntst_ + 1);
    for (int j = 0; j <= ntst_; ++j) mesh_[j] = static_cast<double>(j) / ntst_;
    update_weights();
    fx_.resize(n_, n_);
    fl_.resize(n_);
    f_.resize(n_);
  }

  int n() const { return n_; }
  int ntst() const { return ntst_; }
  int m() const { return m_; }
  int nodes() const { return ntst_ * m_ + 1; }
  int size() const { return nodes() * n_ + 2; }
  int index_period() const { return nodes() * n_; }
  int index_parameter() const { return nodes() * n_ + 1; }
  const std::vector<double>& mesh() const { return mesh_; }
  void set_mesh(std::vector<double> mesh) {
    mesh_ = std::move(mesh);
    update_weights();
  }
  const Basis& basis() const { return basis_; }
  const Vector& weights() const { return weights_; }

  double mesh_time(int node) const {
    const int j = std::min(node / m_, ntst_ - 1);
    const int l = node - j * m_;
    return mesh_[j] + (mesh_[j + 1] - mesh_[j]) * static_cast<double>(l) / m_;
  }

  Eigen::Map<const Matrix> profile(const Vector& z) const { return {z.data(), n_, nodes()}; }

  double dot(const Vector& a, const Vector& b) const { return (weights_.array() * a.array() * b.array()).sum(); }

  // Phase functional: row c with c . (z - z_ref) = int <u - u_ref, u_ref'> ds.
  Vector phase_row(const Vector& z_ref) const {
    Vector row = Vector::Zero(size());
    const auto u = profile(z_ref);
    for (int j = 0; j < ntst_; ++j)
      for (int l = 0; l <= m_; ++l) {
        Vector d = Vector::Zero(n_);
        for (int q = 0; q <= m_; ++q) d += basis_.deriv_at_nodes(l, q) * u.col(j * m_ + q);
        row.segment((j * m_ + l) * n_, n_) += basis_.node_weights(l) * d;  // h_j cancels
      }
    return row;
  }

  // Residual and Jacobian with the last equation  last_row . z = last_value  and the phase condition
  // phase . (z - z_ref) = 0. The Jacobian is kept as per-interval blocks (columns: the m + 1 nodes of
  // the interval, T, lambda_p) plus the two dense rows.
  // Without `with_jacobian` only the residual is computed and the blocks of the last factorisation
  // are left as they are (chord iterations).
  void assemble(const Vector& z, const Vector& phase, const Vector& z_ref, const Vector& last_row,
                double last_value, Vector& residual, bool with_jacobian = true) {
    const int nn = nodes() * n_;
    const int n = n_, m = m_;
    const double period = z(index_period());
    lam_ = lambda_;
    lam_(p_) = z(index_parameter());
    const auto u = profile(z);
    residual.resize(size());
    if (with_jacobian) {
      blocks_.resize(ntst_);
      assembled_z_ = z;
    }
    x_.resize(n);
    du_.resize(n);
    const double* nodes_data = z.data();
    const int ld = m * n;  // leading dimension of a block (column-major)
    for (int j = 0; j < ntst_; ++j) {
      const double h = mesh_[j + 1] - mesh_[j];
      double* block = nullptr;
      if (with_jacobian) {
        blocks_[j].resize(ld, (m + 1) * n + 2);  // every entry is written below
        block = blocks_[j].data();
      }
      for (int k = 0; k < m; ++k) {
        // Collocation polynomial and its derivative at Gauss point k of interval j.
        x_.setZero();
        du_.setZero();
        for (int l = 0; l <= m; ++l) {
          const double a = basis_.at_gauss(k, l), d = basis_.deriv_at_gauss(k, l);
          const double* node = nodes_data + static_cast<std::ptrdiff_t>(j * m + l) * n;
          for (int c = 0; c < n; ++c) {
            x_[c] += a * node[c];
            du_[c] += d * node[c];
          }
        }
        const int row = (j * m + k) * n;
        if (with_jacobian)
          system_.linearise(x_, lam_, p_, f_, fx_, fl_);
        else
          system_.rhs(x_, lam_, f_);
        for (int c = 0; c < n; ++c) residual(row + c) = du_[c] - h * period * f_[c];
        if (!with_jacobian) continue;
        // Rows k n .. k n + n - 1 of the block: D(k, l) I - h T L(k, l) f_x per node l, then -h f and
        // -h T f_lambda.
        for (int l = 0; l <= m; ++l) {
          const double a = -h * period * basis_.at_gauss(k, l), d = basis_.deriv_at_gauss(k, l);
          for (int cc = 0; cc < n; ++cc) {
            double* column = block + static_cast<std::ptrdiff_t>(l * n + cc) * ld + k * n;
            for (int r = 0; r < n; ++r) column[r] = a * fx_(r, cc) + (r == cc ? d : 0.0);
          }
        }
        double* period_column = block + static_cast<std::ptrdiff_t>((m + 1) * n) * ld + k * n;
        double* parameter_column = period_column + ld;
        for (int r = 0; r < n; ++r) {
          period_column[r] = -h * f_[r];
          parameter_column[r] = -h * period * fl_[r];
        }
      }
    }
    const int prow = ntst_ * m_ * n_;
    residual.segment(prow, n_) = u.col(0) - u.col(nodes() - 1);
    residual(nn) = phase.dot(z - z_ref);
    residual(nn + 1) = last_row.dot(z) - last_value;
    dense_rows_.resize(2, size());
    dense_rows_.row(0) = phase.transpose();
    dense_rows_.row(1) = last_row.transpose();
  }

  // Newton on the full system, refactorising on the first kFullNewton iterations and with the Jacobian
  // frozen after (chord iterations, as AUTO's NWTN). Converged when the step, or the estimate
  // |dz_k|^2 / |dz_{k-1}| of the error left after it (contracting iterations), is at most
  // tolerance (1 + |z|_inf). Returns the iterations used, or -1 on failure; z is overwritten.
  int correct(Vector& z, const Vector& phase, const Vector& z_ref, const Vector& last_row, double last_value,
              int max_iterations, double tolerance) {
    Vector residual, step, z_before;
    double previous = -1.0, residual_before = std::numeric_limits<double>::infinity();
    int halvings = 0;
    drift_since_factor_ = std::numeric_limits<double>::infinity();
    for (int it = 1; it <= max_iterations; ++it) {
      assemble(z, phase, z_ref, last_row, last_value, residual, it <= kFullNewton || force_factor_);
      const double residual_norm = residual.lpNorm<Eigen::Infinity>();
      // A step that raised the residual (a kink of a tabulated model makes Newton cycle across it):
      // halve it and retry, refactorising at the damped point.
      if (it > 1 && residual_norm > residual_before && residual_norm > 1e-13 && halvings < kMaxHalvings) {
        step *= 0.5;
        z = z_before + step;
        ++halvings;
        --it;
        previous = -1.0;
        force_factor_ = true;
        continue;
      }
      if (it <= kFullNewton || force_factor_) {
        if (!factor()) return -1;
        drift_since_factor_ = 0.0;
        force_factor_ = false;
      }
      step = solve(-residual);
      if (!step.allFinite()) return -1;
      z_before = z;
      residual_before = residual_norm;
      z += step;
      if (!z.allFinite() || z(index_period()) <= 0.0) return -1;
      const double size = step.lpNorm<Eigen::Infinity>();
      const double scale = tolerance * (1.0 + z.lpNorm<Eigen::Infinity>());
      if (debug_enabled())
        std::fprintf(stderr, "[cycles] newton it %d |dz| %.3e |F| %.3e T %.12g lambda %.12g\n", it, size,
                     residual_norm, z(index_period()), z(index_parameter()));
      drift_since_factor_ += size;
      if (size <= scale) return it;
      if (previous > 0.0 && size < 0.5 * previous && size * size / previous <= scale) return it;
      if (previous > 0.0 && it > kFullNewton && size > previous) return -1;  // chord diverging
      previous = size;
    }
    return -1;
  }

  // Distance (max-norm, summed steps) from the point of the last factorisation to the last iterate.
  double drift_since_factor() const { return drift_since_factor_; }

  // Unit tangent at z: null vector of the Jacobian of the first N n + 1 equations, oriented by and
  // normalised against `orientation` (its last row is orientation in the arclength product).
  // With reuse_factorisation, the factorisation left by the last correct() (same phase and last rows,
  // Jacobian at the iterate before the final Newton update) is used.
  bool tangent(const Vector& z, const Vector& phase, const Vector& z_ref, const Vector& orientation, Vector& t,
               bool reuse_factorisation = false) {
    if (!reuse_factorisation || drift_since_factor_ > 1e-6 * (1.0 + z.lpNorm<Eigen::Infinity>())) {
      if (debug_enabled())
        std::fprintf(stderr, "[cycles] tangent: new factorisation (reuse %d, drift %.3e)\n", reuse_factorisation ? 1 : 0,
                     drift_since_factor_);
      Vector residual;
      const Vector row = weights_.cwiseProduct(orientation);
      assemble(z, phase, z_ref, row, 0.0, residual);
      if (!factor()) return false;
    }
    Vector rhs = Vector::Zero(size());
    rhs(size() - 1) = 1.0;
    t = solve(rhs);
    if (!t.allFinite()) return false;
    t /= std::sqrt(dot(t, t));
    return true;
  }

  // Condensation of the interior nodes (as AUTO): on interval j, Gaussian elimination with row pivoting
  // of the columns of the m - 1 interior nodes leaves n rows in [v_j, v_{j+1}, T, lambda]; these, the
  // periodicity and the two dense rows (their interior parts eliminated) form the reduced system,
  // a periodic block-bidiagonal chain with a border solved by collocation::PeriodicChainLU.
  bool factor() {
    const int interior = (m_ - 1) * n_;
    const int reduced = (ntst_ + 1) * n_ + 2;
    factored_mesh_version_ = -1;
    condensation_.resize(ntst_);
    interval_rows_.resize(ntst_);
    for (int j = 0; j < ntst_; ++j) {
      if (!blocks_[j].allFinite() || !condensation_[j].factor(blocks_[j], n_, interior)) return false;
      interval_rows_[j] = condensation_[j].condensed_rows();
    }
    border_.resize(2, reduced);
    for (int d = 0; d < 2; ++d) {
      for (int j = 0; j <= ntst_; ++j) border_.block(d, j * n_, 1, n_) = dense_rows_.block(d, j * m_ * n_, 1, n_);
      border_.block(d, reduced - 2, 1, 2) = dense_rows_.block(d, size() - 2, 1, 2);
      if (interior == 0) continue;
      for (int j = 0; j < ntst_; ++j) {
        coupling_.noalias() = dense_rows_.block(d, (j * m_ + 1) * n_, 1, interior) * condensation_[j].elimination();
        border_.block(d, j * n_, 1, 2 * n_) -= coupling_.head(2 * n_);
        border_.block(d, reduced - 2, 1, 2) -= coupling_.tail(2);
      }
    }
    if (!border_.allFinite() || !chain_.factor(interval_rows_, border_)) return false;
    factored_z_ = assembled_z_;
    factored_mesh_version_ = mesh_version_;
    return true;
  }

  // Solution of J x = rhs with the factorisation of factor(); rows ordered as in assemble().
  Vector solve(const Vector& rhs) {
    const int interior = (m_ - 1) * n_;
    const int reduced = (ntst_ + 1) * n_ + 2;
    reduced_rhs_.resize(reduced);
    interior_rhs_.resize(ntst_);
    for (int j = 0; j < ntst_; ++j) {
      interval_rhs_ = rhs.segment(j * m_ * n_, m_ * n_);
      condensation_[j].apply(interval_rhs_.data());
      interior_rhs_[j] = interval_rhs_.head(interior);
      reduced_rhs_.segment(j * n_, n_) = interval_rhs_.tail(n_);
    }
    const int prow = ntst_ * m_ * n_;
    reduced_rhs_.segment(ntst_ * n_, n_) = rhs.segment(prow, n_);
    for (int d = 0; d < 2; ++d) {
      double value = rhs(size() - 2 + d);
      if (interior > 0)
        for (int j = 0; j < ntst_; ++j)
          value -= dense_rows_.row(d).segment((j * m_ + 1) * n_, interior).dot(interior_rhs_[j]);
      reduced_rhs_(ntst_ * n_ + n_ + d) = value;
    }
    chain_.solve(reduced_rhs_, reduced_x_);
    const Vector& y = reduced_x_;
    Vector x(size());
    for (int j = 0; j <= ntst_; ++j) x.segment(j * m_ * n_, n_) = y.segment(j * n_, n_);
    x.tail(2) = y.tail(2);
    if (interior > 0) {
      boundary_.resize(2 * n_ + 2);
      for (int j = 0; j < ntst_; ++j) {
        boundary_ << y.segment(j * n_, 2 * n_), y.tail(2);
        x.segment((j * m_ + 1) * n_, interior) = interior_rhs_[j];
        x.segment((j * m_ + 1) * n_, interior).noalias() -= condensation_[j].elimination() * boundary_;
      }
    }
    return x;
  }

  // Monodromy matrix from the collocation equations: on interval j the linearised collocation
  // equations B0 v_0 + B1 [v_1..v_m] = 0 give v_m = M_j v_0; M = M_{NTST-1} ... M_0.
  // When the last factorisation is on this mesh at a Jacobian within kCondensedDrift of z, M_j comes
  // from its condensed rows A_j v_j + B_j v_{j+1} = 0 (the same equations with the interior
  // eliminated: M_j = -B_j^{-1} A_j, as AUTO's FLOWKM); otherwise the Jacobian is evaluated at z.
  Matrix monodromy(const Vector& z) {
    if (factored_mesh_version_ == mesh_version_ && factored_z_.size() == z.size() &&
        (z - factored_z_).lpNorm<Eigen::Infinity>() <= kCondensedDrift * (1.0 + z.lpNorm<Eigen::Infinity>())) {
      Matrix total = Matrix::Identity(n_, n_);
      bool ok = true;
      for (int j = 0; j < ntst_ && ok; ++j) {
        const Matrix& rows = condensation_[j].condensed_rows();
        const Eigen::PartialPivLU<Matrix> right(rows.middleCols(n_, n_));
        total = -right.solve(rows.leftCols(n_) * total);
        ok = total.allFinite();
      }
      if (ok) return total;
    }
    return monodromy_from_jacobian(z);
  }

  Matrix monodromy_from_jacobian(const Vector& z) {
    const double period = z(index_period());
    Vector lam = lambda_;
    lam(p_) = z(index_parameter());
    const auto u = profile(z);
    Matrix total = Matrix::Identity(n_, n_);
    Matrix b0(m_ * n_, n_), b1(m_ * n_, m_ * n_);
    Vector x(n_);
    for (int j = 0; j < ntst_; ++j) {
      const double h = mesh_[j + 1] - mesh_[j];
      for (int k = 0; k < m_; ++k) {
        x.setZero();
        for (int l = 0; l <= m_; ++l) x += basis_.at_gauss(k, l) * u.col(j * m_ + l);
        system_.jacobian(x, lam, fx_);
        for (int l = 0; l <= m_; ++l) {
          Matrix block = -h * period * basis_.at_gauss(k, l) * fx_;
          block.diagonal().array() += basis_.deriv_at_gauss(k, l);
          if (l == 0)
            b0.middleRows(k * n_, n_) = block;
          else
            b1.block(k * n_, (l - 1) * n_, n_, n_) = block;
        }
      }
      const Matrix transfer = -Eigen::PartialPivLU<Matrix>(b1).solve(b0);
      total = transfer.bottomRows(n_) * total;
    }
    return total;
  }

  // Moves to the mesh adapted to z; z and the vectors in `profiles` are interpolated onto it.
  void adapt(Vector& z, std::vector<Vector*> others) {
    const std::vector<double> new_mesh = collocation::adapted_mesh(mesh_, basis_, Matrix(profile(z)));
    auto move = [&](Vector& v) {
      const Matrix nodes_new = collocation::interpolate(mesh_, m_, Matrix(profile(v)), new_mesh);
      v.head(nodes() * n_) = Eigen::Map<const Vector>(nodes_new.data(), nodes_new.size());
    };
    move(z);
    for (Vector* v : others) move(*v);
    mesh_ = new_mesh;
    update_weights();
  }

 private:
  void update_weights() {
    ++mesh_version_;
    weights_ = Vector::Zero(size());
    for (int j = 0; j < ntst_; ++j) {
      const double h = mesh_[j + 1] - mesh_[j];
      for (int l = 0; l <= m_; ++l)
        weights_.segment((j * m_ + l) * n_, n_).array() += h * basis_.node_weights(l);
    }
    weights_(index_period()) = kPeriodWeight;
    weights_(index_parameter()) = kParameterWeight;
  }

  const DynamicalSystem& system_;
  Vector lambda_;
  int p_, n_, ntst_, m_;
  Basis basis_;
  std::vector<double> mesh_;
  Vector weights_;
  Vector f_, fl_;  // f and the continued parameter's column of df/dlambda at a collocation point
  Vector x_, du_, lam_;  // collocation polynomial, its derivative, parameters (assembly scratch)
  Matrix fx_;
  std::vector<Matrix> blocks_;        // per interval: m n x ((m+1) n + 2)
  Matrix dense_rows_;                 // phase and last rows, 2 x size()
  std::vector<collocation::IntervalCondensation> condensation_;
  std::vector<Matrix> interval_rows_;  // condensed rows per interval: n x (2n + 2)
  Matrix border_;                      // phase and last rows on the reduced unknowns
  Eigen::RowVectorXd coupling_;
  collocation::PeriodicChainLU chain_;
  std::vector<Vector> interior_rhs_;
  Vector interval_rhs_, reduced_rhs_, reduced_x_, boundary_;
  // Point of the Jacobian in blocks_, and of the one factorised, with the mesh it was on.
  Vector assembled_z_, factored_z_;
  int mesh_version_ = 0, factored_mesh_version_ = -1;
  double drift_since_factor_ = std::numeric_limits<double>::infinity();
  bool force_factor_ = false;
};

int trivial_index(const Eigen::VectorXcd& mu) {
  int best = 0;
  for (int i = 1; i < mu.size(); ++i)
    if (std::abs(mu(i) - 1.0) < std::abs(mu(best) - 1.0)) best = i;
  return best;
}

// det(M + I) = prod (mu_i + 1): changes sign when a real multiplier crosses -1.
double period_doubling_test(const Eigen::VectorXcd& mu) {
  std::complex<double> product = 1.0;
  for (int i = 0; i < mu.size(); ++i) product *= mu(i) + 1.0;
  return product.real();
}

// prod_{i<j} (mu_i mu_j - 1) over the nontrivial multipliers: vanishes when a complex pair crosses the
// unit circle (Neimark–Sacker) or at a neutral saddle (real pair mu, 1/mu), told apart after location.
double torus_test(const Eigen::VectorXcd& mu) {
  const int t = mu.size() > 0 ? trivial_index(mu) : -1;
  std::complex<double> product = 1.0;
  for (int i = 0; i < mu.size(); ++i)
    for (int j = i + 1; j < mu.size(); ++j)
      if (i != t && j != t) product *= mu(i) * mu(j) - 1.0;
  return product.real();
}

bool has_complex_pair_on_circle(const Eigen::VectorXcd& mu, double tolerance) {
  const int t = trivial_index(mu);
  for (int i = 0; i < mu.size(); ++i)
    if (i != t && std::abs(mu(i).imag()) > 1e-6 && std::abs(std::abs(mu(i)) - 1.0) < tolerance) return true;
  return false;
}

class Continuation {
 public:
  Continuation(const DynamicalSystem& system, ConstVectorRef lambda, int parameter_index,
               const PeriodicOrbitOptions& options)
      : problem_(system, lambda, parameter_index, options.intervals, options.collocation_points),
        options_(options),
        breakpoints_(system.parameter_breakpoints(parameter_index)) {}

  PeriodicContinuationResult run(const SpecialPoint& hopf) {
    PeriodicContinuationResult result;
    const ContinuationOptions& co = options_.continuation;
    const int n = problem_.n();
    const int N = problem_.nodes();
    // Zero-amplitude cycle at the Hopf point and its tangent Re(q e^{2 pi i s}) (AUTO's start).
    Eigen::VectorXcd q = hopf.eigenvector;
    double omega = hopf.omega;
    if (omega < 0.0) {
      omega = -omega;
      q = q.conjugate().eval();
    }
    Point start;
    start.z.resize(problem_.size());
    start.tangent = Vector::Zero(problem_.size());
    for (int i = 0; i < N; ++i) {
      const double s = problem_.mesh_time(i);
      const std::complex<double> phase_factor = std::polar(1.0, 2.0 * std::numbers::pi * s);
      start.z.segment(i * n, n) = hopf.state;
      start.tangent.segment(i * n, n) = (q * phase_factor).real();
    }
    start.z(problem_.index_period()) = 2.0 * std::numbers::pi / omega;
    start.z(problem_.index_parameter()) = hopf.parameter;
    start.tangent /= std::sqrt(problem_.dot(start.tangent, start.tangent));

    // First cycle: amplitude initial_amplitude along the Hopf tangent; the phase reference is the
    // predicted cycle (the Hopf point itself has no phase).
    Point current;
    {
      double ds = options_.initial_amplitude;
      bool ok = false;
      for (int attempt = 0; attempt < 8 && !ok; ++attempt, ds *= 0.5) {
        Vector z_ref = start.z + ds * start.tangent;
        const Vector phase = problem_.phase_row(z_ref);
        Vector z = z_ref;
        const Vector row = problem_.weights().cwiseProduct(start.tangent);
        if (problem_.correct(z, phase, z_ref, row, row.dot(start.z) + ds, co.newton_max_iterations,
                             co.newton_tolerance) < 0)
          continue;
        Vector t;
        if (!problem_.tangent(z, phase, z_ref, start.tangent, t)) continue;
        current.z = z;
        current.tangent = t;
        ok = true;
      }
      if (!ok) {
        result.stop_reason = "no convergence at the first cycle from the Hopf point";
        return result;
      }
    }
    march(current, result);
    return result;
  }

  // Continuation from a known cycle (node values on any mesh): corrected at fixed parameter, then
  // continued with the tangent oriented by `direction` in the parameter.
  PeriodicContinuationResult run(const CyclePoint& cycle, double parameter, int direction) {
    PeriodicContinuationResult result;
    const ContinuationOptions& co = options_.continuation;
    const int n = problem_.n();
    const int m = problem_.m();
    const int ntst = problem_.ntst();
    const int samples = static_cast<int>(cycle.times.size());
    const double period = cycle.period;
    Point current;
    current.z.resize(problem_.size());
    if (samples == ntst * m + 1) {
      // Same discretisation: keep the mesh of the stored cycle.
      std::vector<double> mesh(ntst + 1);
      for (int j = 0; j <= ntst; ++j) mesh[j] = cycle.times[j * m] / period;
      mesh.front() = 0.0;
      mesh.back() = 1.0;
      problem_.set_mesh(mesh);
      for (int i = 0; i < samples; ++i) current.z.segment(i * n, n) = cycle.states[i];
    } else {
      // Other discretisation: piecewise-linear interpolation in time, then Newton.
      for (int i = 0; i < problem_.nodes(); ++i) {
        const double t = problem_.mesh_time(i) * period;
        int k = static_cast<int>(std::upper_bound(cycle.times.begin(), cycle.times.end(), t) - cycle.times.begin());
        k = std::clamp(k, 1, samples - 1);
        const double w = (t - cycle.times[k - 1]) / (cycle.times[k] - cycle.times[k - 1]);
        current.z.segment(i * n, n) = (1.0 - w) * cycle.states[k - 1] + w * cycle.states[k];
      }
    }
    current.z(problem_.index_period()) = period;
    current.z(problem_.index_parameter()) = parameter;
    const Vector z_ref = current.z;
    const Vector phase = problem_.phase_row(z_ref);
    Vector row = Vector::Zero(problem_.size());
    row(problem_.index_parameter()) = 1.0;
    if (problem_.correct(current.z, phase, z_ref, row, parameter, co.newton_max_iterations, co.newton_tolerance) < 0 ||
        !problem_.tangent(current.z, phase, z_ref, row, current.tangent)) {
      result.stop_reason = "no convergence at the starting cycle";
      return result;
    }
    if (direction < 0) current.tangent = -current.tangent;
    march(current, result);
    return result;
  }

 private:
  // Size of an orbit: its largest componentwise excursion.
  static double orbit_size(const CyclePoint& cycle) {
    return (cycle.state_max - cycle.state_min).lpNorm<Eigen::Infinity>();
  }

  // Pseudo-arclength continuation from `current` (already converged, unit tangent) until a stop.
  void march(Point current, PeriodicContinuationResult& result) {
    const ContinuationOptions& co = options_.continuation;
    current.multipliers = multipliers(current.z);
    result.branch.points.push_back(cycle_point(current));

    double ds = co.ds_initial;
    int accepted = 0;
    double largest_size = orbit_size(result.branch.points.back());
    while (true) {
      if (static_cast<int>(result.branch.points.size()) >= co.max_points) {
        result.stop_reason = "max points";
        break;
      }
      Point next;
      int iterations = -1;
      // A step across a known corner of f in the parameter (a node of a linear table) lands on it, and
      // the branch restarts just beyond it in the direction it was going (cross_corner): no failed
      // Newton steps into the corner, and a cycle exactly at the node.
      const int ip = problem_.index_parameter();
      if (const auto bp = breakpoint_between(current.z(ip), current.z(ip) + ds * current.tangent(ip))) {
        Point predicted, landed;
        predicted.z = current.z + ds * current.tangent;
        if (land(current, predicted, *bp, landed)) {
          // The one-sided tangent at the node may point back across it; keep the direction of travel.
          if (landed.tangent(ip) * current.tangent(ip) < 0.0) landed.tangent = -landed.tangent;
          if (cross_corner(landed, next)) {
            detect(current, landed, result);
            result.branch.points.push_back(cycle_point(landed));
            current = landed;
            iterations = 1;
          }
        }
      }
      while (iterations < 0) {
        iterations = step(current, ds, next);
        if (debug_enabled())
          std::fprintf(stderr, "[cycles] step ds %.3e -> %d iterations\n", ds, iterations);
        if (iterations < 0) {
          ds *= 0.5;
          if (ds < co.ds_min) break;
        }
      }
      if (iterations < 0 && cross_corner(current, next)) {
        iterations = 1;
        ds = co.ds_initial;
      }
      if (iterations < 0) {
        result.stop_reason = "step size underflow (no convergence)";
        break;
      }
      next.multipliers = multipliers(next.z);

      const double lam = next.z(problem_.index_parameter());
      if (lam < co.parameter_min || lam > co.parameter_max) {
        const double bound = lam < co.parameter_min ? co.parameter_min : co.parameter_max;
        Point landed;
        if (land(current, next, bound, landed)) {
          detect(current, landed, result);
          result.branch.points.push_back(cycle_point(landed));
        }
        result.stop_reason = "parameter bound";
        break;
      }
      const std::size_t points_before = result.branch.points.size();
      const std::size_t specials_before = result.special_points.size();
      detect(current, next, result);
      result.branch.points.push_back(cycle_point(next));
      current = next;
      // A family that shrinks back to zero size has reached another Hopf point (e.g. the supercritical
      // and subcritical Hopf points of one wing-rock family): beyond it the same cycles repeat, phase
      // shifted, so the branch ends there — and the turn of the parameter there is no fold of cycles.
      double smallest = std::numeric_limits<double>::infinity();
      std::size_t smallest_index = points_before;
      for (std::size_t i = points_before; i < result.branch.points.size(); ++i) {
        const double size = orbit_size(result.branch.points[i]);
        largest_size = std::max(largest_size, size);
        if (size < smallest) smallest = size, smallest_index = i;
      }
      if (smallest < 1e-4 * largest_size) {
        result.branch.points.resize(smallest_index + 1);  // the family ends at its smallest cycle
        auto& found = result.special_points;
        found.erase(std::remove_if(found.begin() + static_cast<std::ptrdiff_t>(specials_before), found.end(),
                                   [](const SpecialPoint& p) { return p.type == SpecialPointType::cycle_fold; }),
                    found.end());
        result.stop_reason = "returned to an equilibrium (Hopf point)";
        result.returned_to_equilibrium = true;
        break;
      }
      if (current.z(problem_.index_period()) > options_.period_max) {
        result.stop_reason = "period bound";
        break;
      }
      if (problem_.profile(current.z).cwiseAbs().maxCoeff() > co.state_bound) {
        result.stop_reason = "state bound";
        break;
      }
      if (iterations <= 3) ds = std::min(1.5 * ds, co.ds_max);
      if (iterations > 6) ds = std::max(0.5 * ds, co.ds_min);
      if (options_.adapt_mesh && ++accepted % kAdaptEvery == 0) {
        problem_.adapt(current.z, {&current.tangent});
        current.tangent /= std::sqrt(problem_.dot(current.tangent, current.tangent));
      }
    }
  }

  // Corrected point at arclength ds from `from` along its tangent; returns Newton iterations or -1.
  // fresh_tangent: the tangent from a Jacobian at the converged point (special-point location).
  int step(const Point& from, double ds, Point& to, bool fresh_tangent = false) {
    const ContinuationOptions& co = options_.continuation;
    const Vector phase = problem_.phase_row(from.z);
    const Vector row = problem_.weights().cwiseProduct(from.tangent);
    to.z = from.z + ds * from.tangent;
    const int it = problem_.correct(to.z, phase, from.z, row, row.dot(from.z) + ds, co.newton_max_iterations,
                                    co.newton_tolerance);
    if (it < 0) return -1;
    if (!problem_.tangent(to.z, phase, from.z, from.tangent, to.tangent, /*reuse_factorisation=*/!fresh_tangent))
      return -1;
    return it;
  }

  // A kink of a tabulated model in the parameter (C0 vector field) can turn the branch by more than 90
  // degrees in the arclength product, so that no pseudo-arclength step crosses it. Steps at fixed
  // parameter just beyond, in the direction the branch was going, with the new tangent oriented the
  // same way in the parameter.
  bool cross_corner(const Point& from, Point& to) {
    const ContinuationOptions& co = options_.continuation;
    const int ip = problem_.index_parameter();
    const double sigma = from.tangent(ip) >= 0.0 ? 1.0 : -1.0;
    const double lam = from.z(ip);
    const Vector phase = problem_.phase_row(from.z);
    Vector row = Vector::Zero(problem_.size());
    row(ip) = 1.0;
    for (double delta : {1e-7, 1e-6, 1e-5, 1e-4}) {
      const double target = lam + sigma * delta * (1.0 + std::abs(lam));
      to.z = from.z;
      to.z(ip) = target;
      if (problem_.correct(to.z, phase, from.z, row, target, co.newton_max_iterations, co.newton_tolerance) < 0)
        continue;
      if (!problem_.tangent(to.z, phase, from.z, sigma * row, to.tangent)) continue;
      if (debug_enabled()) std::fprintf(stderr, "[cycles] crossed a corner at lambda %.12g\n", lam);
      return true;
    }
    return false;
  }

  // Point with the parameter exactly at `bound`, between `from` and `beyond`.
  bool land(const Point& from, const Point& beyond, double bound, Point& to) {
    const ContinuationOptions& co = options_.continuation;
    const int ip = problem_.index_parameter();
    const double l0 = from.z(ip), l1 = beyond.z(ip);
    const double theta = (bound - l0) / (l1 - l0);
    to.z = from.z + theta * (beyond.z - from.z);
    const Vector phase = problem_.phase_row(from.z);
    Vector row = Vector::Zero(problem_.size());
    row(ip) = 1.0;
    if (problem_.correct(to.z, phase, from.z, row, bound, co.newton_max_iterations, co.newton_tolerance) < 0)
      return false;
    if (!problem_.tangent(to.z, phase, from.z, from.tangent, to.tangent)) return false;
    to.multipliers = multipliers(to.z);
    return true;
  }

  Eigen::VectorXcd multipliers(const Vector& z) {
    return Eigen::EigenSolver<Matrix>(problem_.monodromy(z), false).eigenvalues();
  }

  CyclePoint cycle_point(const Point& point) const {
    CyclePoint c;
    const int n = problem_.n();
    const auto u = problem_.profile(point.z);
    c.parameter = point.z(problem_.index_parameter());
    c.period = point.z(problem_.index_period());
    c.times.resize(problem_.nodes());
    c.states.resize(problem_.nodes());
    for (int i = 0; i < problem_.nodes(); ++i) {
      c.times[i] = c.period * problem_.mesh_time(i);
      c.states[i] = u.col(i);
    }
    collocation::extremes(problem_.mesh(), problem_.basis(), Matrix(u), c.state_min, c.state_max);
    c.amplitude = 0.5 * (c.state_max(0) - c.state_min(0));
    c.max_abs = std::max(std::abs(c.state_max(0)), std::abs(c.state_min(0)));
    c.floquet_multipliers = point.multipliers;
    const int t = trivial_index(point.multipliers);
    c.floquet_max_abs = 0.0;
    for (int i = 0; i < n; ++i)
      if (i != t) c.floquet_max_abs = std::max(c.floquet_max_abs, std::abs(point.multipliers(i)));
    c.stable = c.floquet_max_abs < 1.0;
    return c;
  }

  // Sign changes between consecutive points: fold (parameter component of the tangent), period
  // doubling, torus. Each is located by a safeguarded secant on the arclength from `a`.
  void detect(const Point& a, const Point& b, PeriodicContinuationResult& result) {
    const int ip = problem_.index_parameter();
    struct Test {
      SpecialPointType type;
      std::function<double(const Point&)> g;
    };
    const Test tests[] = {
        {SpecialPointType::cycle_fold, [ip](const Point& p) { return p.tangent(ip); }},
        {SpecialPointType::period_doubling, [](const Point& p) { return period_doubling_test(p.multipliers); }},
        {SpecialPointType::torus, [](const Point& p) { return torus_test(p.multipliers); }},
    };
    const bool enabled[] = {options_.continuation.detect_folds, true, true};
    const double ds_ab = problem_.dot(b.z - a.z, a.tangent);
    for (int k = 0; k < 3; ++k) {
      if (!enabled[k]) continue;
      const double ga = tests[k].g(a), gb = tests[k].g(b);
      if (!(ga * gb < 0.0)) continue;
      Point located;
      if (!locate(a, ds_ab, ga, gb, tests[k].g, located)) continue;
      if (tests[k].type == SpecialPointType::torus && !has_complex_pair_on_circle(located.multipliers, 1e-3))
        continue;  // neutral saddle: mu_i mu_j = 1 with a real pair
      SpecialPoint sp;
      sp.type = tests[k].type;
      sp.parameter = located.z(ip);
      sp.state = problem_.profile(located.z).col(0);
      sp.period = located.z(problem_.index_period());
      sp.on_periodic_branch = true;
      sp.branch = -1;
      result.special_points.push_back(sp);
      result.branch.points.push_back(cycle_point(located));
    }
  }

  // Root of g along the arclength s in (0, s_b) from `a` (Illinois false position with bisection
  // safeguard). The parameter at a fold is quadratic in s, so s to ~1e-9 locates it far below 1e-8.
  bool locate(const Point& a, double s_b, double ga, double gb, const std::function<double(const Point&)>& g,
              Point& out) {
    double lo = 0.0, hi = s_b, glo = ga, ghi = gb;
    int side = 0;
    bool have = false;
    for (int it = 0; it < 60; ++it) {
      double s = lo - glo * (hi - lo) / (ghi - glo);
      if (!(s > std::min(lo, hi) && s < std::max(lo, hi))) s = 0.5 * (lo + hi);
      Point p;
      if (step(a, s, p, /*fresh_tangent=*/true) < 0) return have;
      p.multipliers = multipliers(p.z);
      const double gs = g(p);
      out = p;
      have = true;
      if (gs == 0.0 || std::abs(hi - lo) < 1e-12 * (1.0 + std::abs(s_b))) break;
      if ((gs > 0.0) == (glo > 0.0)) {
        lo = s;
        glo = gs;
        if (side == -1) ghi *= 0.5;
        side = -1;
      } else {
        hi = s;
        ghi = gs;
        if (side == 1) glo *= 0.5;
        side = 1;
      }
      if (std::abs(hi - lo) < 1e-11 * (1.0 + std::abs(s_b))) break;
    }
    return have;
  }

  CollocationProblem problem_;
  const PeriodicOrbitOptions& options_;
  std::vector<double> breakpoints_;  // parameter values where f has a corner (sorted)

  // The breakpoint strictly between parameter values a and b nearest to a, if any.
  std::optional<double> breakpoint_between(double a, double b) const {
    const double lo = std::min(a, b), hi = std::max(a, b), margin = 1e-10 * (1.0 + std::abs(a));
    std::optional<double> nearest;
    for (double bp : breakpoints_)
      if (bp > lo + margin && bp < hi - margin && (!nearest || std::abs(bp - a) < std::abs(*nearest - a)))
        nearest = bp;
    return nearest;
  }
};

}  // namespace

PeriodicContinuationResult continue_cycles_from_hopf(const DynamicalSystem& system, const SpecialPoint& hopf,
                                                     ConstVectorRef lambda, int parameter_index,
                                                     const PeriodicOrbitOptions& options) {
  if (const std::string error = options.validate(); !error.empty())
    throw std::invalid_argument("continue_cycles_from_hopf: " + error);
  const int n = system.dimension();
  const int np = static_cast<int>(system.parameters().size());
  if (hopf.type != SpecialPointType::hopf) throw std::invalid_argument("continue_cycles_from_hopf: point is not a Hopf point");
  if (hopf.state.size() != n || hopf.eigenvector.size() != n)
    throw std::invalid_argument("continue_cycles_from_hopf: Hopf state and eigenvector must have dimension() entries");
  if (!(std::abs(hopf.omega) > 0.0)) throw std::invalid_argument("continue_cycles_from_hopf: Hopf omega must be nonzero");
  if (lambda.size() != np) throw std::invalid_argument("continue_cycles_from_hopf: lambda must have parameters().size() entries");
  if (parameter_index < 0 || parameter_index >= np)
    throw std::invalid_argument("continue_cycles_from_hopf: parameter_index out of range");
  if (hopf.eigenvector.norm() == 0.0) throw std::invalid_argument("continue_cycles_from_hopf: Hopf eigenvector is zero");
  Vector lam = lambda;
  lam(parameter_index) = hopf.parameter;
  Continuation continuation(system, lam, parameter_index, options);
  return continuation.run(hopf);
}

PeriodicContinuationResult continue_cycles_from_cycle(const DynamicalSystem& system, const CyclePoint& start,
                                                      ConstVectorRef lambda, int parameter_index, int direction,
                                                      const PeriodicOrbitOptions& options) {
  if (const std::string error = options.validate(); !error.empty())
    throw std::invalid_argument("continue_cycles_from_cycle: " + error);
  const int n = system.dimension();
  const int np = static_cast<int>(system.parameters().size());
  if (start.times.size() < 3 || start.times.size() != start.states.size())
    throw std::invalid_argument("continue_cycles_from_cycle: start needs >= 3 times and as many states");
  for (const Vector& x : start.states)
    if (x.size() != n) throw std::invalid_argument("continue_cycles_from_cycle: states must have dimension() entries");
  if (!(start.period > 0.0)) throw std::invalid_argument("continue_cycles_from_cycle: period must be > 0");
  if (lambda.size() != np) throw std::invalid_argument("continue_cycles_from_cycle: lambda must have parameters().size() entries");
  if (parameter_index < 0 || parameter_index >= np)
    throw std::invalid_argument("continue_cycles_from_cycle: parameter_index out of range");
  if (direction != 1 && direction != -1) throw std::invalid_argument("continue_cycles_from_cycle: direction must be +1 or -1");
  Continuation continuation(system, lambda, parameter_index, options);
  return continuation.run(start, lambda(parameter_index), direction);
}

}  // namespace wingrock::dynamics
