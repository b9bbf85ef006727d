#include "wingrock/fullorder/turbulence_model.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Sparse>

#include "wingrock/fullorder/gradients.hpp"
#include "wingrock/fullorder/spalart_allmaras.hpp"
#include "wingrock/fullorder/viscous_flux.hpp"
#include "wingrock/fullorder/wall_distance.hpp"
#include "vec3_ops.hpp"

namespace wingrock::fullorder {

std::string TurbulenceOptions::validate() const {
  if (!(farfield_viscosity_ratio > 0.0)) return "farfield_viscosity_ratio must be > 0";
  if (!(cfl_factor > 0.0)) return "cfl_factor must be > 0";
  if (!(max_relative_decrease > 0.0 && max_relative_decrease <= 1.0)) return "max_relative_decrease must be in (0, 1]";
  if (linear_max_iterations < 1) return "linear_max_iterations must be >= 1";
  if (!(linear_tolerance > 0.0 && linear_tolerance < 1.0)) return "linear_tolerance must be in (0, 1)";
  return {};
}

std::vector<std::string> turbulence_model_names() { return {"sa", "sa_neg"}; }

namespace {

using vec3::dot;


// Spalart-Allmaras, standard ("sa") or negative ("sa_neg"); see turbulence_model.hpp for the
// discretisation and spalart_allmaras.hpp for the formulas.
class SpalartAllmaras final : public TurbulenceModel {
 public:
  SpalartAllmaras(FlowResidual& flow, const TurbulenceOptions& options, bool negative)
      : flow_(flow), options_(options), negative_(negative), gradients_(flow.mesh(), GradientStencil::face) {
    const Mesh& mesh = flow.mesh();
    const auto nc = static_cast<std::size_t>(mesh.num_cells());
    compute_wall_distance();
    const FlowVector& w = flow.free_stream();
    const Gas& gas = flow.gas();
    nu_inf_ = laminar_viscosity(gas, w[4] / (w[0] * gas.gas_constant)) / w[0];
    nu_tilde_inf_ = options.farfield_viscosity_ratio * nu_inf_;
    c_inf_ = sound_speed(w, gas.gamma);
    nu_tilde_.assign(nc, nu_tilde_inf_);
    mu_t_.assign(nc, sa::eddy_viscosity(w[0], nu_tilde_inf_, nu_inf_));
    flow_.set_eddy_viscosity(mu_t_);
    residual_.resize(nc);
    packed_.resize(nc);
    packed_boundary_.resize(static_cast<std::size_t>(mesh.num_faces() - mesh.num_interior_faces()));
    packed_gradient_.resize(nc);
    diagonal_.resize(nc);
    spectral_.resize(nc);
  }

  std::string_view name() const override { return negative_ ? "sa_neg" : "sa"; }
  int num_variables() const override { return 1; }
  std::vector<std::string> variable_names() const override { return {"nu_tilde"}; }
  std::span<double> state() override { return nu_tilde_; }
  std::span<const double> state() const override { return nu_tilde_; }
  std::span<const double> eddy_viscosity() const override { return mu_t_; }
  std::span<const double> wall_distance() const override { return distance_; }

  void set_free_stream_state() override { std::fill(nu_tilde_.begin(), nu_tilde_.end(), nu_tilde_inf_); }

  void update_eddy_viscosity() override {
    const auto w = flow_.primitive();
    for (std::size_t c = 0; c < nu_tilde_.size(); ++c) mu_t_[c] = sa::eddy_viscosity(w[c][0], nu_tilde_[c], nu(w[c]));
    flow_.set_eddy_viscosity(mu_t_);
  }

  double residual_norm() override {
    assemble(false, 1.0);
    return norm();
  }

  void set_time_term(std::vector<double> diagonal, std::vector<double> source) override {
    if ((!diagonal.empty() && diagonal.size() != nu_tilde_.size()) || diagonal.size() != source.size())
      throw std::invalid_argument("turbulence set_time_term: one coefficient and one source per cell expected (" +
                                  std::to_string(nu_tilde_.size()) + "), got " + std::to_string(diagonal.size()) + " and " +
                                  std::to_string(source.size()));
    time_diagonal_ = std::move(diagonal);
    time_source_ = std::move(source);
  }

  void update_geometry(bool recompute_wall_distance) override {
    gradients_ = LeastSquaresGradients(flow_.mesh(), GradientStencil::face);
    if (recompute_wall_distance) compute_wall_distance();
  }

  TurbulenceStep implicit_step(double cfl) override {
    assemble(true, cfl * options_.cfl_factor);
    TurbulenceStep step;
    step.residual = norm();
    const auto n = static_cast<Eigen::Index>(nu_tilde_.size());
    Eigen::SparseMatrix<double, Eigen::RowMajor> a(n, n);
    a.setFromTriplets(triplets_.begin(), triplets_.end());
    Eigen::VectorXd rhs(n);
    for (Eigen::Index c = 0; c < n; ++c) rhs[c] = -residual_[static_cast<std::size_t>(c)];
    Eigen::BiCGSTAB<Eigen::SparseMatrix<double, Eigen::RowMajor>, Eigen::IncompleteLUT<double>> solver;
    solver.preconditioner().setDroptol(1e-4);
    solver.preconditioner().setFillfactor(4);
    solver.setMaxIterations(options_.linear_max_iterations);
    solver.setTolerance(options_.linear_tolerance);
    solver.compute(a);
    const Eigen::VectorXd du = solver.solve(rhs);
    step.linear_iterations = static_cast<int>(solver.iterations());
    for (std::size_t c = 0; c < nu_tilde_.size(); ++c) {
      const double d = du[static_cast<Eigen::Index>(c)];
      if (!std::isfinite(d)) {
        const Vec3& x = flow_.mesh().cell_centroids()[c];
        throw std::domain_error("turbulence (" + std::string(name()) + "): non-finite update in cell " + std::to_string(c) +
                                " at (" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) + ")");
      }
      double next = nu_tilde_[c] + d;
      // sa: positivity by an under-relaxed decrease, then the clip at 0.
      if (!negative_) next = std::max({next, (1.0 - options_.max_relative_decrease) * nu_tilde_[c], 0.0});
      nu_tilde_[c] = next;
    }
    return step;
  }

 private:
  void compute_wall_distance() {
    const Mesh& mesh = flow_.mesh();
    std::vector<std::size_t> walls;
    for (std::size_t p = 0; p < mesh.patches().size(); ++p)
      if (flow_.boundary_of_patch()[p].kind == BoundaryKind::no_slip_wall) walls.push_back(p);
    distance_ = fullorder::wall_distance(mesh, walls);
    for (double& d : distance_) d = std::min(d, 1e10);  // no wall: no destruction
  }

  double nu(const FlowVector& w) const {
    const Gas& gas = flow_.gas();
    return laminar_viscosity(gas, w[4] / (w[0] * gas.gas_constant)) / w[0];
  }

  double norm() const {
    double sum = 0.0;
    for (double r : residual_) sum += r * r;
    return std::sqrt(sum) / (nu_tilde_inf_ * c_inf_);
  }

  // Residual R_c = integral of (u . grad nu - P + D - diffusion) over cell c, and (when `jacobian`) the
  // first-order implicit matrix V/dtau + dR/dnu in triplets_.
  void assemble(bool jacobian, double cfl) {
    const Mesh& mesh = flow_.mesh();
    const Index nc = mesh.num_cells(), nf = mesh.num_faces(), ni = mesh.num_interior_faces();
    const auto w = flow_.primitive();
    const auto bw = flow_.boundary_face_states();
    const auto grad = flow_.gradients();
    const auto normals = flow_.unit_normals();
    const auto areas = flow_.face_areas();
    const auto vn = flow_.face_normal_speeds();
    const auto centres = mesh.cell_centroids();
    const auto face_centres = mesh.face_centroids();
    const auto volumes = mesh.cell_volumes();

    // Gradients of nu_tilde (packed into the first slot of the flow gradient operator).
    for (std::size_t c = 0; c < static_cast<std::size_t>(nc); ++c) packed_[c] = {nu_tilde_[c], 0, 0, 0, 0};
    for (Index f = ni; f < nf; ++f) {
      const auto b = static_cast<std::size_t>(f - ni);
      const auto o = static_cast<std::size_t>(mesh.face_owner(f));
      double value = nu_tilde_[o];
      switch (flow_.boundary_of_face(f).kind) {
        case BoundaryKind::no_slip_wall: value = 0.0; break;
        case BoundaryKind::farfield:
        case BoundaryKind::prescribed: {
          const Vec3 u{w[o][1], w[o][2], w[o][3]};
          if (dot(u, normals[static_cast<std::size_t>(f)]) - vn[static_cast<std::size_t>(f)] < 0.0) value = nu_tilde_inf_;
          break;
        }
        default: break;
      }
      packed_boundary_[b] = {value, 0, 0, 0, 0};
    }
    gradients_.compute(mesh, packed_, packed_boundary_, packed_gradient_);

    std::fill(residual_.begin(), residual_.end(), 0.0);
    std::fill(diagonal_.begin(), diagonal_.end(), 0.0);
    std::fill(spectral_.begin(), spectral_.end(), 0.0);
    triplets_.clear();
    const double inv_sigma = 1.0 / sa::sigma;
    // Diffusion coefficient of the flux out of cell `c` through a face with face values nu_f, nut_f:
    // (1/sigma) (nu_f + (fn + cb2) nut_f - cb2 nut_c), the cb2 term in divergence form; clipped at 0.
    auto diffusion_coefficient = [&](double nu_f, double nut_f, double nut_c) {
      const double chi = nut_f / nu_f;
      const double fn = negative_ ? sa::fn(chi) : 1.0;
      return std::max(inv_sigma * (nu_f + (fn + sa::cb2) * nut_f - sa::cb2 * nut_c), 0.0);
    };
    for (Index f = 0; f < nf; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      const Vec3& n = normals[fi];
      const double area = areas[fi];
      const auto o = static_cast<std::size_t>(mesh.face_owner(f));
      if (f < ni) {
        const auto nb = static_cast<std::size_t>(mesh.face_neighbour(f));
        const double q = 0.5 * (dot({w[o][1], w[o][2], w[o][3]}, n) + dot({w[nb][1], w[nb][2], w[nb][3]}, n)) - vn[fi];
        // First-order upwind, non-conservative: (nu_upwind - nu_c) q_out |S| per side.
        const double inflow_o = std::min(q, 0.0) * area, inflow_n = std::min(-q, 0.0) * area;
        residual_[o] += inflow_o * (nu_tilde_[nb] - nu_tilde_[o]);
        residual_[nb] += inflow_n * (nu_tilde_[o] - nu_tilde_[nb]);
        const Vec3 d{centres[nb][0] - centres[o][0], centres[nb][1] - centres[o][1], centres[nb][2] - centres[o][2]};
        const double length = std::sqrt(dot(d, d));
        const Vec3 avg{0.5 * (packed_gradient_[o][0][0] + packed_gradient_[nb][0][0]),
                       0.5 * (packed_gradient_[o][0][1] + packed_gradient_[nb][0][1]),
                       0.5 * (packed_gradient_[o][0][2] + packed_gradient_[nb][0][2])};
        const double g = dot(corrected_face_gradient(avg, nu_tilde_[o], nu_tilde_[nb], d), n);  // along n, out of o
        const double nu_f = 0.5 * (nu(w[o]) + nu(w[nb])), nut_f = 0.5 * (nu_tilde_[o] + nu_tilde_[nb]);
        const double k_o = diffusion_coefficient(nu_f, nut_f, nu_tilde_[o]);
        const double k_n = diffusion_coefficient(nu_f, nut_f, nu_tilde_[nb]);
        residual_[o] -= k_o * g * area;
        residual_[nb] += k_n * g * area;
        const double normal_share = std::abs(dot(d, n)) / (length * length) * area;  // d(g)/d(nu_nb) |S|
        spectral_[o] += std::abs(q) * area + k_o * normal_share;
        spectral_[nb] += std::abs(q) * area + k_n * normal_share;
        if (jacobian) {
          diagonal_[o] += -inflow_o + k_o * normal_share;
          diagonal_[nb] += -inflow_n + k_n * normal_share;
          triplets_.emplace_back(static_cast<int>(o), static_cast<int>(nb), inflow_o - k_o * normal_share);
          triplets_.emplace_back(static_cast<int>(nb), static_cast<int>(o), inflow_n - k_n * normal_share);
        }
      } else {
        const auto b = static_cast<std::size_t>(f - ni);
        const BoundaryKind kind = flow_.boundary_of_face(f).kind;
        if (kind == BoundaryKind::farfield || kind == BoundaryKind::prescribed) {
          const double q = dot({w[o][1], w[o][2], w[o][3]}, n) - vn[fi];
          const double inflow = std::min(q, 0.0) * area;
          residual_[o] += inflow * (nu_tilde_inf_ - nu_tilde_[o]);
          spectral_[o] += std::abs(q) * area;
          if (jacobian) diagonal_[o] += -inflow;
        } else if (kind == BoundaryKind::no_slip_wall) {
          const Vec3& xf = face_centres[fi];
          const Vec3 d{xf[0] - centres[o][0], xf[1] - centres[o][1], xf[2] - centres[o][2]};
          const double length = std::sqrt(dot(d, d));
          const double g = dot(corrected_face_gradient(packed_gradient_[o][0], nu_tilde_[o], 0.0, d), n);
          const double nu_f = nu(bw[b]);
          const double k_o = diffusion_coefficient(nu_f, 0.0, nu_tilde_[o]);
          residual_[o] -= k_o * g * area;
          const double normal_share = std::abs(dot(d, n)) / (length * length) * area;
          spectral_[o] += k_o * normal_share;
          if (jacobian) diagonal_[o] += k_o * normal_share;
        }
        // symmetry, slip wall: zero gradient, no convection through the face.
      }
    }
    // Sources at the cell centres.
    for (std::size_t c = 0; c < static_cast<std::size_t>(nc); ++c) {
      const FlowGradient& g = grad[c];
      const double wx = g[3][1] - g[2][2], wy = g[1][2] - g[3][0], wz = g[2][0] - g[1][1];
      const double omega = std::sqrt(wx * wx + wy * wy + wz * wz);
      const sa::Source s = sa::source(nu_tilde_[c], nu(w[c]), omega, distance_[c], options_.ft2, negative_);
      residual_[c] -= (s.production - s.destruction) * volumes[c];
      if (jacobian) {
        // The net slope where it adds to the diagonal, and at least the frozen-coefficient destruction
        // (a larger diagonal only under-relaxes).
        const double slope = -sa::source_derivative(nu_tilde_[c], nu(w[c]), omega, distance_[c], options_.ft2, negative_);
        const double frozen = std::max(s.d_destruction, 0.0) - std::min(s.d_production, 0.0);
        diagonal_[c] += std::max(slope, frozen) * volumes[c];
      }
    }
    // Dual time: the physical-time term (set_time_term).
    if (!time_diagonal_.empty())
      for (std::size_t c = 0; c < static_cast<std::size_t>(nc); ++c) {
        residual_[c] += time_diagonal_[c] * nu_tilde_[c] - time_source_[c];
        if (jacobian) diagonal_[c] += time_diagonal_[c];
      }
    if (jacobian)
      for (std::size_t c = 0; c < static_cast<std::size_t>(nc); ++c)
        triplets_.emplace_back(static_cast<int>(c), static_cast<int>(c), diagonal_[c] + spectral_[c] / cfl);
  }

  FlowResidual& flow_;
  TurbulenceOptions options_;
  bool negative_;
  LeastSquaresGradients gradients_;
  std::vector<double> distance_, nu_tilde_, mu_t_, residual_, diagonal_, spectral_;
  std::vector<double> time_diagonal_, time_source_;  // dual time (set_time_term), or empty
  std::vector<FlowVector> packed_, packed_boundary_;
  std::vector<FlowGradient> packed_gradient_;
  std::vector<Eigen::Triplet<double>> triplets_;
  double nu_inf_ = 0.0, nu_tilde_inf_ = 0.0, c_inf_ = 0.0;
};

}  // namespace

std::unique_ptr<TurbulenceModel> make_turbulence_model(std::string_view name, FlowResidual& flow,
                                                       const TurbulenceOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument("turbulence options: " + problem);
  if (flow.options().model != FlowModel::navier_stokes)
    throw std::invalid_argument("turbulence model '" + std::string(name) + "' needs the navier_stokes flow model");
  if (name == "sa") return std::make_unique<SpalartAllmaras>(flow, options, false);
  if (name == "sa_neg") return std::make_unique<SpalartAllmaras>(flow, options, true);
  std::string list;
  for (const std::string& n : turbulence_model_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown turbulence model '" + std::string(name) + "' (known: " + list + ")");
}

}  // namespace wingrock::fullorder
