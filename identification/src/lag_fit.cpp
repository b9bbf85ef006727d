#include "wingrock/identification/lag_fit.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <ceres/ceres.h>
#include <nlopt.hpp>

#include "lag_kernels.hpp"
#include "wingrock/identification/record_signals.hpp"

namespace wingrock::identification {

namespace {

using lag_detail::pchip_evaluate;
using lag_detail::pchip_slopes;
using lag_detail::RobustLoss;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPhiMergeTolerance = 1e-6;  // rad: static roll angles closer than this are one node

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

std::string broken(const char* key, double value, const char* constraint) {
  return std::string(key) + " must be " + constraint + ", got " + number(value);
}

std::string alpha_text(double alpha) { return "alpha " + number(alpha * kDegPerRad) + " deg"; }

RobustLoss parse_loss(const std::string& name) {
  if (name == "huber") return RobustLoss::huber;
  if (name == "cauchy") return RobustLoss::cauchy;
  return RobustLoss::none;
}

// A forced or free record, prepared for simulation.
struct DynamicData {
  std::string name;
  bool holdout = false;
  bool free_x0 = false;
  std::vector<double> t, phi, p, phat, cl;
};

struct StaticData {
  std::string name;
  bool holdout = false;
  std::vector<double> phi, cl;
};

struct Group {
  double alpha = 0.0;
  std::vector<DynamicData> dynamic;
  std::vector<StaticData> statics;
};

// The static row of one group: node values and PCHIP slopes on the common grid.
struct Row {
  std::vector<double> y, s;
};

// Model Cl along a record for theta = (tau1, tau2, clp) and static nodes (y, s) on `grid`, from
// Cl_v(t0) = *x0 (or the steady start u(t0) when x0 is null).
template <class T>
void simulate_record(const DynamicData& d, const T* theta, const T* x0, const std::vector<double>& grid, const T* y,
                     const T* s, T* cl_model) {
  const std::size_t n = grid.size();
  const T& tau1 = theta[0];
  const T& tau2 = theta[1];
  const T& clp = theta[2];
  T u_prev = pchip_evaluate(grid.data(), y, s, n, T(d.phi[0]) - tau2 * d.p[0]);
  T x = x0 != nullptr ? *x0 : u_prev;
  cl_model[0] = x + clp * d.phat[0];
  for (std::size_t k = 1; k < d.t.size(); ++k) {
    const T u = pchip_evaluate(grid.data(), y, s, n, T(d.phi[k]) - tau2 * d.p[k]);
    x = lag_detail::lag_step(x, u_prev, u, d.t[k] - d.t[k - 1], tau1);
    cl_model[k] = x + clp * d.phat[k];
    u_prev = u;
  }
}

// Model Cl of a record in double precision. With `free_x0`, Cl_v(t0) is the least-squares value for
// the data (Cl is affine in it, d Cl_k / d Cl_v(t0) = exp(-(t_k - t0) / tau1)), returned in *x0_out.
std::vector<double> simulate_double(const DynamicData& d, const std::array<double, 3>& theta,
                                    const std::vector<double>& grid, const Row& row, bool free_x0,
                                    double* x0_out) {
  std::vector<double> model(d.t.size());
  if (!free_x0) {
    simulate_record<double>(d, theta.data(), nullptr, grid, row.y.data(), row.s.data(), model.data());
    if (x0_out != nullptr) *x0_out = model[0] - theta[2] * d.phat[0];
    return model;
  }
  const double zero = 0.0;
  simulate_record<double>(d, theta.data(), &zero, grid, row.y.data(), row.s.data(), model.data());
  double num = 0.0, den = 0.0;
  std::vector<double> g(d.t.size());
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    g[k] = std::exp(-(d.t[k] - d.t[0]) / theta[0]);
    num += g[k] * (model[k] - d.cl[k]);
    den += g[k] * g[k];
  }
  const double x0 = den > 0.0 ? -num / den : 0.0;
  for (std::size_t k = 0; k < d.t.size(); ++k) model[k] += x0 * g[k];
  if (x0_out != nullptr) *x0_out = x0;
  return model;
}

// Output-error residuals of one dynamic record. Parameter blocks: theta (3), [x0 (1) when free_x0],
// [static row (n) when table_free; else the fixed row].
struct DynamicResidual {
  const DynamicData* data;
  const std::vector<double>* grid;
  const std::vector<double>* fixed_row;
  bool free_x0;
  bool table_free;
  RobustLoss loss;
  double loss_scale;
  double weight = 1.0;  // 1 / the record's noise level (per-record weighting), else 1

  template <class T>
  bool operator()(T const* const* blocks, T* residuals) const {
    int b = 0;
    const T* theta = blocks[b++];
    const T* x0 = free_x0 ? blocks[b++] : nullptr;
    const std::size_t n = grid->size();
    std::vector<T> y(n), s(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = table_free ? blocks[b][i] : T((*fixed_row)[i]);
    pchip_slopes(grid->data(), y.data(), n, s.data());
    simulate_record(*data, theta, x0, *grid, y.data(), s.data(), residuals);
    for (std::size_t k = 0; k < data->cl.size(); ++k)
      residuals[k] = weight * lag_detail::robust_residual(T(residuals[k] - data->cl[k]), loss, loss_scale);
    return true;
  }
};

// Equation-error residuals Cl_st(phi_i) - Cl_i of one static record; one block: the static row.
struct StaticResidual {
  const StaticData* data;
  const std::vector<double>* grid;
  RobustLoss loss;
  double loss_scale;
  double weight = 1.0;

  template <class T>
  bool operator()(T const* const* blocks, T* residuals) const {
    const std::size_t n = grid->size();
    std::vector<T> s(n);
    pchip_slopes(grid->data(), blocks[0], n, s.data());
    for (std::size_t i = 0; i < data->phi.size(); ++i)
      residuals[i] = weight * lag_detail::robust_residual(
          T(pchip_evaluate(grid->data(), blocks[0], s.data(), n, T(data->phi[i])) - data->cl[i]), loss, loss_scale);
    return true;
  }
};

ceres::Solver::Options solver_options(const LagFitOptions& options) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  return so;
}

Row make_row(std::vector<double> y, const std::vector<double>& grid) {
  Row row;
  row.y = std::move(y);
  row.s.resize(row.y.size());
  pchip_slopes(grid.data(), row.y.data(), grid.size(), row.s.data());
  return row;
}

// Stage 1: the static row from the group's fitted static records (least squares on the node values,
// started from the linear interpolation of the points).
Row fit_static_row(const Group& group, const std::vector<double>& grid, const LagFitOptions& options) {
  std::vector<std::pair<double, double>> points;
  for (const StaticData& s : group.statics)
    if (!s.holdout)
      for (std::size_t i = 0; i < s.phi.size(); ++i) points.emplace_back(s.phi[i], s.cl[i]);
  std::sort(points.begin(), points.end());
  auto interpolate = [&](double x) {
    if (points.size() == 1 || x <= points.front().first) return points.front().second;
    if (x >= points.back().first) return points.back().second;
    auto it = std::lower_bound(points.begin(), points.end(), std::make_pair(x, -1e300));
    const auto& hi = *it;
    const auto& lo = *(it - 1);
    if (hi.first - lo.first < 1e-15) return hi.second;
    return lo.second + (hi.second - lo.second) * (x - lo.first) / (hi.first - lo.first);
  };
  std::vector<double> y(grid.size());
  for (std::size_t j = 0; j < grid.size(); ++j) y[j] = interpolate(grid[j]);

  ceres::Problem problem;
  const RobustLoss loss = parse_loss(options.robust_loss);
  for (const StaticData& s : group.statics) {
    if (s.holdout) continue;
    auto* cost = new ceres::DynamicAutoDiffCostFunction<StaticResidual, 4>(
        new StaticResidual{&s, &grid, loss, options.robust_loss_scale});
    cost->AddParameterBlock(static_cast<int>(grid.size()));
    cost->SetNumResiduals(static_cast<int>(s.phi.size()));
    problem.AddResidualBlock(cost, nullptr, y.data());
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(options), &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw std::runtime_error(alpha_text(group.alpha) + ": the static-row fit failed: " + summary.BriefReport());
  return make_row(std::move(y), grid);
}

struct GlobalSearch {
  const Group* group;
  const std::vector<double>* grid;
  const Row* row;
  RobustLoss loss;
  double loss_scale;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  std::array<double, 3> best_theta{};

  double objective(const std::array<double, 3>& theta) {
    ++evaluations;
    double sum = 0.0;
    for (const DynamicData& d : group->dynamic) {
      if (d.holdout) continue;
      const std::vector<double> model = simulate_double(d, theta, *grid, *row, d.free_x0, nullptr);
      for (std::size_t k = 0; k < model.size(); ++k) {
        const double r = lag_detail::robust_residual(model[k] - d.cl[k], loss, loss_scale);
        sum += r * r;
      }
    }
    if (!std::isfinite(sum)) sum = std::numeric_limits<double>::max();
    if (sum < best) {
      best = sum;
      best_theta = theta;
    }
    return sum;
  }
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free algorithms only
  auto* search = static_cast<GlobalSearch*>(data);
  return search->objective({x[0], x[1], x[2]});
}

std::vector<double> merge_sorted(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  std::vector<double> merged;
  for (double v : values)
    if (merged.empty() || v - merged.back() > kPhiMergeTolerance) merged.push_back(v);
  return merged;
}

std::vector<double> derive_phi_grid(const std::vector<Group>& groups, int max_points) {
  std::vector<std::vector<double>> per_group;
  std::vector<double> all;
  for (const Group& g : groups) {
    std::vector<double> phis;
    for (const StaticData& s : g.statics)
      if (!s.holdout) phis.insert(phis.end(), s.phi.begin(), s.phi.end());
    per_group.push_back(merge_sorted(phis));
    all.insert(all.end(), phis.begin(), phis.end());
  }
  const std::vector<double> grid = merge_sorted(all);
  bool every_group_has_all = true;
  for (const std::vector<double>& phis : per_group)
    for (double v : grid) {
      auto it = std::lower_bound(phis.begin(), phis.end(), v - kPhiMergeTolerance);
      if (it == phis.end() || std::abs(*it - v) > kPhiMergeTolerance) every_group_has_all = false;
    }
  if (every_group_has_all && grid.size() >= 2) return grid;
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  std::size_t count = static_cast<std::size_t>(max_points);
  for (const std::vector<double>& phis : per_group) {
    lo = std::max(lo, phis.front());
    hi = std::min(hi, phis.back());
    count = std::min(count, phis.size());
  }
  if (!(hi > lo) || count < 2)
    throw std::invalid_argument(
        "the static records of the alpha groups do not share a phi range with 2 or more points: give "
        "LagFitOptions::phi_grid");
  std::vector<double> uniform(count);
  for (std::size_t j = 0; j < count; ++j)
    uniform[j] = lo + (hi - lo) * static_cast<double>(j) / static_cast<double>(count - 1);
  return uniform;
}

std::vector<double> column_of(const datasets::Record& record, const char* name) {
  try {
    return record.column(name);
  } catch (const std::out_of_range& e) {
    throw std::invalid_argument(e.what());
  }
}

void check_finite(const std::vector<double>& values, const datasets::Record& record, const char* column) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument("record '" + record.name + "': column '" + column + "' is not finite at row " +
                                  std::to_string(i));
}

double value_or(double value, double fallback) { return std::isfinite(value) ? value : fallback; }

DynamicData prepare_dynamic(const datasets::Record& record, const rom::RigParameters& rig,
                            LagInitialState mode) {
  DynamicData d;
  d.name = record.name;
  d.t = column_of(record, "t");
  d.phi = column_of(record, "phi");
  d.cl = column_of(record, "Cl");
  if (d.t.size() < 2)
    throw std::invalid_argument("record '" + record.name + "': a dynamic record needs at least 2 samples");
  check_finite(d.t, record, "t");
  check_finite(d.phi, record, "phi");
  check_finite(d.cl, record, "Cl");
  for (std::size_t k = 1; k < d.t.size(); ++k)
    if (!(d.t[k] > d.t[k - 1]))
      throw std::invalid_argument("record '" + record.name + "': column 't' is not strictly increasing at row " +
                                  std::to_string(k));
  try {
    d.p = roll_rate(record);
  } catch (const std::out_of_range& e) {
    throw std::invalid_argument(e.what());
  }
  check_finite(d.p, record, "p");
  const double span = value_or(record.conditions.span, rig.span);
  const double speed = value_or(record.conditions.speed, rig.speed);
  d.phat.resize(d.p.size());
  for (std::size_t k = 0; k < d.p.size(); ++k) d.phat[k] = d.p[k] * span / (2.0 * speed);
  d.free_x0 = mode == LagInitialState::free ||
              (mode == LagInitialState::automatic && record.kind == datasets::RecordKind::forced);
  return d;
}

StaticData prepare_static(const datasets::Record& record) {
  StaticData s;
  s.name = record.name;
  s.phi = column_of(record, "phi");
  s.cl = column_of(record, "Cl");
  if (s.phi.empty()) throw std::invalid_argument("record '" + record.name + "': no static points");
  check_finite(s.phi, record, "phi");
  check_finite(s.cl, record, "Cl");
  return s;
}

double data_range(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}

RecordResidual residual_of(const std::string& name, const std::vector<double>& model, const std::vector<double>& data,
                           bool holdout) {
  RecordResidual r;
  r.record = name;
  r.samples = data.size();
  double sum = 0.0;
  for (std::size_t k = 0; k < data.size(); ++k) sum += (model[k] - data[k]) * (model[k] - data[k]);
  r.rms = std::sqrt(sum / static_cast<double>(data.size()));
  r.range = data_range(data);
  r.nrmse = r.range > 0.0 ? r.rms / r.range : kNaN;
  r.holdout = holdout;
  return r;
}

std::string phi_node_name(double phi) { return "cl_st[" + number(phi * kDegPerRad) + "]"; }

// Noise level of each residual block at the current optimum: sigma_r^2 = SSR_r / (N_r - h_r), h_r the
// sum of the block's leverages (diagonal of the hat matrix J (J^T J)^+ J^T, from a rank-revealing QR of
// the whole Jacobian), i.e. the block's share of the fitted degrees of freedom. A block with less than
// one residual degree of freedom, or no residual, gets the pooled level.
std::vector<double> record_noise_levels(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& blocks,
                                        const std::vector<int>& sizes) {
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = blocks;
  eo.apply_loss_function = true;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  double cost = 0.0;
  problem.Evaluate(eo, &cost, &residuals, nullptr, &crs);
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row)
    for (int i = crs.rows[row]; i < crs.rows[row + 1]; ++i) jacobian(row, crs.cols[i]) = crs.values[i];
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(jacobian);
  const Eigen::Index rank = qr.rank();
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(jacobian.rows(), rank);
  const Eigen::VectorXd leverage = q.rowwise().squaredNorm();
  const double total_dof = static_cast<double>(jacobian.rows() - rank);
  const double pooled = total_dof > 0.0 ? 2.0 * cost / total_dof : 0.0;
  std::vector<double> sigma(blocks.size());
  Eigen::Index offset = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    double ssr = 0.0, h = 0.0;
    for (int i = 0; i < sizes[b]; ++i) {
      ssr += residuals[offset + i] * residuals[offset + i];
      h += leverage[offset + i];
    }
    offset += sizes[b];
    const double dof = static_cast<double>(sizes[b]) - h;
    const double level = dof >= 1.0 && ssr > 0.0 ? ssr / dof : pooled;
    sigma[b] = level > 0.0 ? std::sqrt(level) : 1.0;
  }
  return sigma;
}

// WINGROCK_DEBUG_LAGFIT set: the wall time of each stage of a group's fit on stderr.
class StageClock {
 public:
  explicit StageClock(double alpha) : alpha_(alpha), enabled_(std::getenv("WINGROCK_DEBUG_LAGFIT") != nullptr) {}
  void lap(const char* stage) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    std::fprintf(stderr, "lag fit %s: %s %.1f ms (CPU %.1f ms)\n", alpha_text(alpha_).c_str(), stage,
                 std::chrono::duration<double, std::milli>(now - last_).count(),
                 1e3 * static_cast<double>(cpu - last_cpu_) / CLOCKS_PER_SEC);
    last_ = now;
    last_cpu_ = cpu;
  }

 private:
  double alpha_;
  bool enabled_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::clock_t last_cpu_ = std::clock();
};

struct GroupOutcome {
  AlphaFit fit;
  LagAlphaEstimate estimate;
};

GroupOutcome fit_group(const Group& group, const std::vector<double>& grid, const LagFitOptions& options) {
  const RobustLoss loss = parse_loss(options.robust_loss);
  const std::size_t ng = grid.size();
  GroupOutcome out;
  out.fit.alpha = group.alpha;
  out.estimate.alpha = group.alpha;

  StageClock clock(group.alpha);
  // Stage 1: static row.
  const Row static_row = fit_static_row(group, grid, options);

  clock.lap("static row");
  // Stage 2: global search over the (tau1, tau2, Clp) box with the static row held.
  GlobalSearch search{&group, &grid, &static_row, loss, options.robust_loss_scale};
  std::array<double, 3> theta{options.tau1_initial, options.tau2_initial, options.clp_initial};
  const std::array<double, 3> lower{options.tau1_min, options.tau2_min, options.clp_min};
  const std::array<double, 3> upper{options.tau1_max, options.tau2_max, options.clp_max};
  std::string global_text = "no global search";
  if (options.global_algorithm != "none") {
    const nlopt::algorithm algorithm =
        options.global_algorithm == "GN_CRS2_LM" ? nlopt::GN_CRS2_LM : nlopt::GN_DIRECT_L;
    nlopt::opt opt(algorithm, 3);
    opt.set_lower_bounds(std::vector<double>(lower.begin(), lower.end()));
    opt.set_upper_bounds(std::vector<double>(upper.begin(), upper.end()));
    opt.set_min_objective(nlopt_objective, &search);
    opt.set_maxeval(options.global_max_evaluations);
    nlopt::srand(options.global_seed);
    std::vector<double> x{theta.begin(), theta.end()};
    for (int i = 0; i < 3; ++i) x[i] = std::clamp(x[i], lower[i], upper[i]);
    double f = 0.0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {
      // NLopt signals stopping by round-off or forced stops by exceptions; the best point seen is kept.
    }
    if (!std::isfinite(search.best) || search.best == std::numeric_limits<double>::max())
      throw std::runtime_error(alpha_text(group.alpha) + ": the global search found no finite objective");
    theta = search.best_theta;
    global_text = "NLopt " + options.global_algorithm + ": " + std::to_string(search.evaluations) +
                  " evaluations, cost " + number(search.best);
  } else {
    search.objective(theta);
  }
  out.estimate.global_ssr = search.best;
  out.estimate.global_evaluations = search.evaluations;

  clock.lap("global search");
  // Stage 3: Ceres polish of everything free.
  std::vector<double> table = static_row.y;
  std::vector<const DynamicData*> fit_dynamic;
  for (const DynamicData& d : group.dynamic)
    if (!d.holdout) fit_dynamic.push_back(&d);
  std::vector<double> x0s(fit_dynamic.size(), 0.0);
  ceres::Problem problem;
  // Per fitted record in the problem: its residual block, functor weight and sample count (for the
  // per-record weighting).
  std::vector<ceres::ResidualBlockId> block_ids;
  std::vector<double*> weights;
  std::vector<int> block_sizes;
  for (std::size_t i = 0; i < fit_dynamic.size(); ++i) {
    const DynamicData& d = *fit_dynamic[i];
    if (d.free_x0) simulate_double(d, theta, grid, static_row, true, &x0s[i]);
    auto* functor = new DynamicResidual{&d, &grid, &static_row.y, d.free_x0, options.fit_static, loss,
                                        options.robust_loss_scale};
    weights.push_back(&functor->weight);
    block_sizes.push_back(static_cast<int>(d.t.size()));
    auto* cost = new ceres::DynamicAutoDiffCostFunction<DynamicResidual, 4>(functor);
    std::vector<double*> blocks{theta.data()};
    cost->AddParameterBlock(3);
    if (d.free_x0) {
      cost->AddParameterBlock(1);
      blocks.push_back(&x0s[i]);
    }
    if (options.fit_static) {
      cost->AddParameterBlock(static_cast<int>(ng));
      blocks.push_back(table.data());
    }
    cost->SetNumResiduals(static_cast<int>(d.t.size()));
    block_ids.push_back(problem.AddResidualBlock(cost, nullptr, blocks));
  }
  if (options.fit_static)
    for (const StaticData& s : group.statics) {
      if (s.holdout) continue;
      auto* functor = new StaticResidual{&s, &grid, loss, options.robust_loss_scale};
      weights.push_back(&functor->weight);
      block_sizes.push_back(static_cast<int>(s.phi.size()));
      auto* cost = new ceres::DynamicAutoDiffCostFunction<StaticResidual, 4>(functor);
      cost->AddParameterBlock(static_cast<int>(ng));
      cost->SetNumResiduals(static_cast<int>(s.phi.size()));
      block_ids.push_back(problem.AddResidualBlock(cost, nullptr, table.data()));
    }
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(theta.data(), i, lower[i]);
    problem.SetParameterUpperBound(theta.data(), i, upper[i]);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(options), &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw std::runtime_error(alpha_text(group.alpha) + ": the Ceres polish failed: " + summary.BriefReport());
  out.estimate.polish_iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.estimate.residual_evaluations = summary.num_residual_evaluations;
  out.estimate.jacobian_evaluations = summary.num_jacobian_evaluations;
  std::string weighting_text;
  if (options.record_weighting == "per_record" && block_ids.size() >= 2) {
    const std::vector<double> sigma = record_noise_levels(problem, block_ids, block_sizes);
    for (std::size_t r = 0; r < weights.size(); ++r) *weights[r] = 1.0 / sigma[r];
    ceres::Solver::Summary second;
    ceres::Solve(solver_options(options), &problem, &second);
    if (!second.IsSolutionUsable())
      throw std::runtime_error(alpha_text(group.alpha) + ": the weighted Ceres polish failed: " + second.BriefReport());
    out.estimate.polish_iterations += static_cast<int>(second.iterations.size()) - 1;
    out.estimate.residual_evaluations += second.num_residual_evaluations;
    out.estimate.jacobian_evaluations += second.num_jacobian_evaluations;
    summary = second;
    weighting_text = " (records weighted by their noise levels)";
  }
  const Row row = options.fit_static ? make_row(table, grid) : static_row;

  // Residuals, SSR and counts over the fitted records; hold-out records simulated.
  std::size_t n = 0, free_states = 0;
  double ssr = 0.0;
  std::size_t fit_index = 0;
  for (const DynamicData& d : group.dynamic) {
    std::vector<double> model;
    LagInitialStateEstimate state{d.name, 0.0, d.free_x0};
    if (!d.holdout && d.free_x0) {
      const double x0 = x0s[fit_index];
      model.resize(d.t.size());
      simulate_record<double>(d, theta.data(), &x0, grid, row.y.data(), row.s.data(), model.data());
      state.cl_v0 = x0;
    } else {
      model = simulate_double(d, theta, grid, row, d.free_x0, &state.cl_v0);
    }
    if (!d.holdout) ++fit_index;
    RecordResidual r = residual_of(d.name, model, d.cl, d.holdout);
    if (!d.holdout) {
      n += r.samples;
      ssr += r.rms * r.rms * static_cast<double>(r.samples);
      if (d.free_x0) ++free_states;
      out.estimate.records.push_back(d.name);
    } else {
      out.estimate.holdout_records.push_back(d.name);
    }
    out.fit.records.push_back(std::move(r));
    out.estimate.initial_states.push_back(state);
  }
  for (const StaticData& s : group.statics) {
    std::vector<double> model(s.phi.size());
    for (std::size_t i = 0; i < s.phi.size(); ++i)
      model[i] = pchip_evaluate(grid.data(), row.y.data(), row.s.data(), ng, s.phi[i]);
    RecordResidual r = residual_of(s.name, model, s.cl, s.holdout);
    if (!s.holdout) {
      n += r.samples;
      ssr += r.rms * r.rms * static_cast<double>(r.samples);
      out.estimate.records.push_back(s.name);
    } else {
      out.estimate.holdout_records.push_back(s.name);
    }
    out.fit.records.push_back(std::move(r));
  }
  const std::size_t k = 3 + ng + free_states;
  const InformationCriteria ic = information_criteria(ssr, n, k);
  out.fit.observations = n;
  out.fit.ssr = ssr;
  out.fit.aic = ic.aic;
  out.fit.bic = ic.bic;
  out.fit.nrmse = pooled_nrmse(out.fit.records, false);
  out.fit.holdout_nrmse = pooled_nrmse(out.fit.records, true);

  // sigma^2 of the (weighted) residuals in the problem: 2 x Ceres' cost = sum of weighted squares, plus
  // the static points outside the problem (held row) at unit weight.
  double weighted_ssr = 2.0 * summary.final_cost;
  if (!options.fit_static)
    for (const RecordResidual& r : out.fit.records)
      if (!r.holdout && std::find_if(group.statics.begin(), group.statics.end(), [&](const StaticData& s) {
                          return s.name == r.record;
                        }) != group.statics.end())
        weighted_ssr += r.rms * r.rms * static_cast<double>(r.samples);
  const double sigma2 = n > k ? weighted_ssr / static_cast<double>(n - k) : kNaN;

  clock.lap("polish and residuals");
  // Stage 4: covariance of the listed parameters (the full problem's, marginalised), scaled by sigma^2.
  const std::size_t listed = 3 + (options.fit_static ? ng : 0);
  Eigen::MatrixXd covariance;
  {
    ceres::Covariance::Options co;
    // Dense SVD: a Jacobian with reciprocal condition number below 1e-14 (Ceres' default) makes Compute
    // fail, which the report states as an unavailable covariance.
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = 0;
    co.num_threads = 1;
    co.apply_loss_function = true;
    ceres::Covariance cov(co);
    std::vector<const double*> blocks{theta.data()};
    if (options.fit_static) blocks.push_back(table.data());
    if (cov.Compute(blocks, &problem)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(listed, listed);
      if (cov.GetCovarianceMatrix(blocks, c.data()) && c.allFinite()) covariance = c * sigma2;
    }
  }
  const bool have_covariance = covariance.rows() == static_cast<Eigen::Index>(listed) && std::isfinite(sigma2);

  std::vector<double> values{theta[0], theta[1], theta[2]};
  std::vector<std::string> names{"tau1_s", "tau2_s", "Clp"};
  std::vector<double> lows(lower.begin(), lower.end()), highs(upper.begin(), upper.end());
  if (options.fit_static)
    for (std::size_t j = 0; j < ng; ++j) {
      values.push_back(table[j]);
      names.push_back(phi_node_name(grid[j]));
      lows.push_back(-std::numeric_limits<double>::infinity());
      highs.push_back(std::numeric_limits<double>::infinity());
    }
  double table_scale = 0.0;
  for (std::size_t j = 0; options.fit_static && j < ng; ++j) table_scale = std::max(table_scale, std::abs(table[j]));
  for (std::size_t i = 0; i < listed; ++i) {
    ParameterEstimate p;
    p.name = names[i];
    if (i >= 3) p.scale = table_scale;  // the static table's entries
    p.estimate.value = values[i];
    p.estimate.std = have_covariance ? std::sqrt(std::max(0.0, covariance(i, i))) : kNaN;
    p.lower = lows[i];
    p.upper = highs[i];
    if (std::isfinite(p.lower) && std::isfinite(p.upper)) {
      const double margin = 1e-8 * (p.upper - p.lower);
      p.at_bound = values[i] <= p.lower + margin || values[i] >= p.upper - margin;
    }
    out.fit.parameters.push_back(p);
  }
  if (have_covariance) {
    out.fit.correlation.resize(listed, listed);
    for (std::size_t i = 0; i < listed; ++i)
      for (std::size_t j = 0; j < listed; ++j) {
        const double d = std::sqrt(covariance(i, i) * covariance(j, j));
        out.fit.correlation(i, j) = i == j ? 1.0 : (d > 0.0 ? covariance(i, j) / d : kNaN);
      }
  }
  out.estimate.tau1 = out.fit.parameters[0].estimate;
  out.estimate.tau2 = out.fit.parameters[1].estimate;
  out.estimate.clp = out.fit.parameters[2].estimate;
  out.estimate.cl_static = row.y;
  out.estimate.cl_static_std.assign(ng, kNaN);
  if (options.fit_static)
    for (std::size_t j = 0; j < ng; ++j) out.estimate.cl_static_std[j] = out.fit.parameters[3 + j].estimate.std;

  out.fit.solver_summary = global_text + "; Ceres LM: " + std::to_string(out.estimate.polish_iterations) +
                           " iterations, cost " + number(2.0 * summary.final_cost) + ", " +
                           ceres::TerminationTypeToString(summary.termination_type) + weighting_text;
  clock.lap("covariance");
  append_identifiability_warnings(out.fit, options.identifiability);
  return out;
}

}  // namespace

std::string LagFitOptions::validate() const {
  if (!(tau1_min > 0.0) || !std::isfinite(tau1_min)) return broken("tau1_min", tau1_min, "finite and > 0");
  if (!(tau1_max > tau1_min) || !std::isfinite(tau1_max)) return broken("tau1_max", tau1_max, "finite and > tau1_min");
  if (!(tau2_min >= 0.0) || !std::isfinite(tau2_min)) return broken("tau2_min", tau2_min, "finite and >= 0");
  if (!(tau2_max > tau2_min) || !std::isfinite(tau2_max)) return broken("tau2_max", tau2_max, "finite and > tau2_min");
  if (!std::isfinite(clp_min)) return broken("clp_min", clp_min, "finite");
  if (!(clp_max > clp_min) || !std::isfinite(clp_max)) return broken("clp_max", clp_max, "finite and > clp_min");
  if (!(tau1_initial >= tau1_min && tau1_initial <= tau1_max))
    return broken("tau1_initial", tau1_initial, "in [tau1_min, tau1_max]");
  if (!(tau2_initial >= tau2_min && tau2_initial <= tau2_max))
    return broken("tau2_initial", tau2_initial, "in [tau2_min, tau2_max]");
  if (!(clp_initial >= clp_min && clp_initial <= clp_max))
    return broken("clp_initial", clp_initial, "in [clp_min, clp_max]");
  if (!phi_grid.empty()) {
    if (phi_grid.size() < 2) return "phi_grid must have at least 2 nodes, got " + std::to_string(phi_grid.size());
    for (std::size_t i = 0; i < phi_grid.size(); ++i) {
      if (!std::isfinite(phi_grid[i])) return "phi_grid must be finite, node " + std::to_string(i) + " is not";
      if (i > 0 && !(phi_grid[i] > phi_grid[i - 1]))
        return "phi_grid must be strictly increasing, it is not at node " + std::to_string(i);
    }
  }
  if (max_derived_grid_points < 2) return broken("max_derived_grid_points", max_derived_grid_points, ">= 2");
  if (global_algorithm != "GN_DIRECT_L" && global_algorithm != "GN_CRS2_LM" && global_algorithm != "none")
    return "global_algorithm must be GN_DIRECT_L, GN_CRS2_LM or none, got '" + global_algorithm + "'";
  if (global_max_evaluations <= 0) return broken("global_max_evaluations", global_max_evaluations, "> 0");
  if (robust_loss != "none" && robust_loss != "huber" && robust_loss != "cauchy")
    return "robust_loss must be none, huber or cauchy, got '" + robust_loss + "'";
  if (!(robust_loss_scale > 0.0) || !std::isfinite(robust_loss_scale))
    return broken("robust_loss_scale", robust_loss_scale, "finite and > 0");
  if (max_iterations <= 0) return broken("max_iterations", max_iterations, "> 0");
  if (!(function_tolerance > 0.0)) return broken("function_tolerance", function_tolerance, "> 0");
  if (record_weighting != "per_record" && record_weighting != "uniform")
    return "record_weighting must be per_record or uniform, got '" + record_weighting + "'";
  if (const std::string e = identifiability.validate(); !e.empty()) return "identifiability: " + e;
  for (double a : alphas)
    if (!std::isfinite(a)) return "alphas must be finite";
  if (!(alpha_tolerance > 0.0)) return broken("alpha_tolerance", alpha_tolerance, "> 0");
  return {};
}

LagFitResult fit_lag_model(std::span<const datasets::Record> records, const rom::RigParameters& rig,
                           const LagFitOptions& options) {
  if (const std::string e = options.validate(); !e.empty()) throw std::invalid_argument("lag fit options: " + e);
  if (const std::string e = rig.validate(); !e.empty()) throw std::invalid_argument("lag fit rig: " + e);
  LagFitResult result;
  result.rig = rig;
  result.options = options;
  result.report.family = "lag";

  for (const std::string& name : options.holdout) {
    const bool found = std::any_of(records.begin(), records.end(), [&](const auto& r) { return r.name == name; });
    if (!found) throw std::invalid_argument("hold-out record '" + name + "' is not in the campaign");
  }
  auto is_holdout = [&](const std::string& name) {
    return std::find(options.holdout.begin(), options.holdout.end(), name) != options.holdout.end();
  };
  auto selected = [&](double alpha) {
    if (options.alphas.empty()) return true;
    return std::any_of(options.alphas.begin(), options.alphas.end(),
                       [&](double a) { return std::abs(a - alpha) <= options.alpha_tolerance; });
  };
  for (double a : options.alphas) {
    const bool found = std::any_of(records.begin(), records.end(), [&](const datasets::Record& r) {
      return r.kind != datasets::RecordKind::rotary && std::abs(r.conditions.alpha - a) <= options.alpha_tolerance;
    });
    if (!found) throw std::invalid_argument("no static, forced or free record at " + alpha_text(a));
  }

  // Group the usable records by alpha.
  std::vector<const datasets::Record*> usable;
  for (const datasets::Record& r : records) {
    if (r.kind == datasets::RecordKind::rotary || !selected(r.conditions.alpha)) {
      result.ignored_records.push_back(r.name);
      continue;
    }
    if (!std::isfinite(r.conditions.alpha))
      throw std::invalid_argument("record '" + r.name + "': alpha is not given");
    usable.push_back(&r);
  }
  std::stable_sort(usable.begin(), usable.end(), [](const datasets::Record* a, const datasets::Record* b) {
    return a->conditions.alpha < b->conditions.alpha;
  });
  std::vector<Group> groups;
  double group_first = 0.0;
  std::vector<double> alpha_sums;
  for (const datasets::Record* r : usable) {
    if (groups.empty() || r->conditions.alpha - group_first > options.alpha_tolerance) {
      groups.emplace_back();
      alpha_sums.push_back(0.0);
      group_first = r->conditions.alpha;
    }
    Group& g = groups.back();
    alpha_sums.back() += r->conditions.alpha;
    if (r->kind == datasets::RecordKind::static_points) {
      StaticData s = prepare_static(*r);
      s.holdout = is_holdout(r->name);
      g.statics.push_back(std::move(s));
    } else {
      DynamicData d = prepare_dynamic(*r, rig, options.initial_state);
      d.holdout = is_holdout(r->name);
      g.dynamic.push_back(std::move(d));
    }
  }
  if (groups.empty()) throw std::invalid_argument("no static, forced or free records to fit the lag model to");
  for (std::size_t i = 0; i < groups.size(); ++i) {
    Group& g = groups[i];
    g.alpha = alpha_sums[i] / static_cast<double>(g.statics.size() + g.dynamic.size());
    if (std::none_of(g.statics.begin(), g.statics.end(), [](const StaticData& s) { return !s.holdout; }))
      throw std::invalid_argument(alpha_text(g.alpha) + ": no static records to fit the static moment Cl_st from");
    if (std::none_of(g.dynamic.begin(), g.dynamic.end(), [](const DynamicData& d) { return !d.holdout; }))
      throw std::invalid_argument(alpha_text(g.alpha) + ": no forced or free records to fit tau1, tau2, Clp to");
  }

  result.phi_grid = options.phi_grid.empty() ? derive_phi_grid(groups, options.max_derived_grid_points)
                                             : options.phi_grid;
  result.options.phi_grid = result.phi_grid;

  for (const Group& g : groups) {
    GroupOutcome outcome = fit_group(g, result.phi_grid, options);
    for (const std::string& w : outcome.fit.warnings) result.report.warnings.push_back(w);
    for (const std::string& name : outcome.estimate.records) result.records_used.push_back(name);
    for (const std::string& name : outcome.estimate.holdout_records) result.holdout_records.push_back(name);
    result.report.groups.push_back(std::move(outcome.fit));
    result.estimates.push_back(std::move(outcome.estimate));
  }
  return result;
}

std::unique_ptr<rom::LagModel> make_lag_model(const LagFitResult& result) {
  const std::size_t m = result.estimates.size();
  if (m == 0) throw std::invalid_argument("make_lag_model: the fit result has no alpha groups");
  const std::vector<double>& grid = result.phi_grid;
  if (m == 1) {
    const LagAlphaEstimate& e = result.estimates.front();
    const double one_degree = kPi / 180.0;
    rom::StaticTable table({e.alpha - one_degree, e.alpha + one_degree}, grid, {e.cl_static, e.cl_static},
                           rom::Interpolation::linear);
    return std::make_unique<rom::LagModel>(std::move(table), rom::AlphaCoefficient::scalar(e.clp.value),
                                           rom::AlphaCoefficient::scalar(e.tau1.value),
                                           rom::AlphaCoefficient::scalar(e.tau2.value));
  }
  std::vector<double> alpha, clp, tau1, tau2;
  std::vector<std::vector<double>> rows;
  for (const LagAlphaEstimate& e : result.estimates) {
    alpha.push_back(e.alpha);
    clp.push_back(e.clp.value);
    tau1.push_back(e.tau1.value);
    tau2.push_back(e.tau2.value);
    rows.push_back(e.cl_static);
  }
  auto table_of = [&](std::vector<double> values) {
    return rom::AlphaCoefficient::table(
        rom::Table1D(alpha, std::move(values), rom::Interpolation::linear, rom::OutOfRange::clamp));
  };
  rom::StaticTable table(alpha, grid, rows, rom::Interpolation::linear);
  return std::make_unique<rom::LagModel>(std::move(table), table_of(clp), table_of(tau1), table_of(tau2));
}

std::vector<double> simulate_lag_record(const LagFitResult& result, const datasets::Record& record) {
  if (record.kind != datasets::RecordKind::forced && record.kind != datasets::RecordKind::free)
    throw std::invalid_argument("record '" + record.name + "': only forced and free records are simulated");
  const LagAlphaEstimate* nearest = nullptr;
  for (const LagAlphaEstimate& e : result.estimates)
    if (nearest == nullptr ||
        std::abs(e.alpha - record.conditions.alpha) < std::abs(nearest->alpha - record.conditions.alpha))
      nearest = &e;
  if (nearest == nullptr || !(std::abs(nearest->alpha - record.conditions.alpha) <= result.options.alpha_tolerance))
    throw std::invalid_argument("record '" + record.name + "': no fitted group at " +
                                alpha_text(record.conditions.alpha));
  const DynamicData d = prepare_dynamic(record, result.rig, result.options.initial_state);
  const Row row = make_row(nearest->cl_static, result.phi_grid);
  const std::array<double, 3> theta{nearest->tau1.value, nearest->tau2.value, nearest->clp.value};
  for (const LagInitialStateEstimate& s : nearest->initial_states)
    if (s.record == record.name && s.free) {
      std::vector<double> model(d.t.size());
      simulate_record<double>(d, theta.data(), &s.cl_v0, result.phi_grid, row.y.data(), row.s.data(), model.data());
      return model;
    }
  return simulate_double(d, theta, result.phi_grid, row, d.free_x0, nullptr);
}

std::vector<double> simulate_lag_response(std::span<const double> t, std::span<const double> u, double tau1,
                                          double x0) {
  if (t.empty() || t.size() != u.size())
    throw std::invalid_argument("simulate_lag_response: t and u must be non-empty and of equal length");
  if (!(tau1 > 0.0)) throw std::invalid_argument("simulate_lag_response: tau1 must be > 0, got " + number(tau1));
  std::vector<double> x(t.size());
  x[0] = x0;
  for (std::size_t k = 1; k < t.size(); ++k) x[k] = lag_detail::lag_step(x[k - 1], u[k - 1], u[k], t[k] - t[k - 1], tau1);
  return x;
}

}  // namespace wingrock::identification
