#include "wingrock/fullorder/convective_flux.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace wingrock::fullorder {

std::string ConvectiveFluxOptions::validate() const {
  if (!(entropy_fix >= 0.0 && entropy_fix < 1.0)) return "entropy_fix must be in [0, 1)";
  if (!(reference_mach > 0.0 && reference_mach <= 1.0)) return "reference_mach must be in (0, 1]";
  return {};
}

namespace {

double harten(double lambda, double delta) {
  const double a = std::abs(lambda);
  return a >= delta || delta <= 0.0 ? a : 0.5 * (lambda * lambda + delta * delta) / delta;
}

}  // namespace

// Roe (1981) with the dissipation written wave by wave (Blazek, Computational Fluid Dynamics, sec. 4.3.3).
// On a moving face the eigenvectors are those of the fixed face, the eigenvalues shift by -vn_grid.
FlowVector roe_flux(const FlowVector& wl, const FlowVector& wr, const Vec3& n, double vn_grid, double gamma,
                    const ConvectiveFluxOptions& options) {
  const FlowVector fl = euler_flux(wl, n, vn_grid, gamma), fr = euler_flux(wr, n, vn_grid, gamma);
  // Reciprocals once (this flux is the residual's most expensive kernel).
  const double sl = std::sqrt(wl[0]), sr = std::sqrt(wr[0]), inv = 1.0 / (sl + sr);
  const double enthalpy_factor = gamma / (gamma - 1.0);
  const double hl = enthalpy_factor * wl[4] / wl[0] + 0.5 * (wl[1] * wl[1] + wl[2] * wl[2] + wl[3] * wl[3]);
  const double hr = enthalpy_factor * wr[4] / wr[0] + 0.5 * (wr[1] * wr[1] + wr[2] * wr[2] + wr[3] * wr[3]);
  const double rho = sl * sr;
  const double u = (sl * wl[1] + sr * wr[1]) * inv, v = (sl * wl[2] + sr * wr[2]) * inv,
               w = (sl * wl[3] + sr * wr[3]) * inv, h = (sl * hl + sr * hr) * inv;
  const double q2 = u * u + v * v + w * w;
  const double c = std::sqrt(std::max((gamma - 1.0) * (h - 0.5 * q2), 1e-300));
  const double inv_c = 1.0 / c, inv_c2 = inv_c * inv_c;
  const double un = u * n[0] + v * n[1] + w * n[2];
  const double q = un - vn_grid;

  const double drho = wr[0] - wl[0], dp = wr[4] - wl[4];
  const double du = wr[1] - wl[1], dv = wr[2] - wl[2], dw = wr[3] - wl[3];
  const double dun = du * n[0] + dv * n[1] + dw * n[2];
  const double delta = options.entropy_fix * c;
  const double l1 = harten(q - c, delta), l2 = std::abs(q), l5 = harten(q + c, delta);
  // LM-Roe: the velocity jump seen by the acoustic waves scaled by the local Mach number (Rieper 2011),
  // of the velocity relative to the face (normal component shifted), so a moving face sees what a fixed
  // face sees in the relative flow.
  const double relative_speed = std::sqrt(std::max(q2 - un * un + q * q, 0.0));
  const double dun_acoustic = options.low_mach ? std::min(1.0, relative_speed * inv_c) * dun : dun;

  const double a1 = l1 * (dp - rho * c * dun_acoustic) * (0.5 * inv_c2);
  const double a5 = l5 * (dp + rho * c * dun_acoustic) * (0.5 * inv_c2);
  const double a2 = l2 * (drho - dp * inv_c2);
  const double ar = l2 * rho;  // shear waves
  const double dut = du - dun * n[0], dvt = dv - dun * n[1], dwt = dw - dun * n[2];

  FlowVector diss;
  diss[0] = a1 + a2 + a5;
  diss[1] = a1 * (u - c * n[0]) + a2 * u + ar * dut + a5 * (u + c * n[0]);
  diss[2] = a1 * (v - c * n[1]) + a2 * v + ar * dvt + a5 * (v + c * n[1]);
  diss[3] = a1 * (w - c * n[2]) + a2 * w + ar * dwt + a5 * (w + c * n[2]);
  diss[4] = a1 * (h - c * un) + a2 * 0.5 * q2 + ar * (u * dut + v * dvt + w * dwt) + a5 * (h + c * un);

  FlowVector f;
  for (int k = 0; k < kFlowVariables; ++k) f[k] = 0.5 * (fl[k] + fr[k] - diss[k]);
  return f;
}

// AUSM+-up, M.-S. Liou, J. Comput. Phys. 214 (2006) 137-170, eqs. (19)-(26), with beta = 1/8,
// K_p = 0.25, K_u = 0.75, sigma = 1, and the interface sound speed the mean of the two sides.
FlowVector ausm_up_flux(const FlowVector& wl, const FlowVector& wr, const Vec3& n, double vn_grid, double gamma,
                        const ConvectiveFluxOptions& options) {
  constexpr double beta = 0.125, kp = 0.25, ku = 0.75, sigma = 1.0;
  const double cl = sound_speed(wl, gamma), cr = sound_speed(wr, gamma), c = 0.5 * (cl + cr);
  const double ql = wl[1] * n[0] + wl[2] * n[1] + wl[3] * n[2] - vn_grid;
  const double qr = wr[1] * n[0] + wr[2] * n[1] + wr[3] * n[2] - vn_grid;
  const double ml = ql / c, mr = qr / c;
  const double mbar2 = 0.5 * (ql * ql + qr * qr) / (c * c);
  const double mo = std::sqrt(std::min(1.0, std::max(mbar2, options.reference_mach * options.reference_mach)));
  const double fa = mo * (2.0 - mo);
  const double alpha = 3.0 / 16.0 * (-4.0 + 5.0 * fa * fa);

  auto m2 = [](double m, double s) { return s * 0.25 * (m + s) * (m + s); };  // s = +1 or -1
  auto m4 = [&](double m, double s) {
    if (std::abs(m) >= 1.0) return 0.5 * (m + s * std::abs(m));
    return m2(m, s) * (1.0 - s * 16.0 * beta * m2(m, -s));
  };
  auto p5 = [&](double m, double s) {
    if (std::abs(m) >= 1.0) return 0.5 * (m + s * std::abs(m)) / m;
    return m2(m, s) * ((s * 2.0 - m) - s * 16.0 * alpha * m * m2(m, -s));
  };

  const double rho_half = 0.5 * (wl[0] + wr[0]);
  const double m_half = m4(ml, 1.0) + m4(mr, -1.0) -
                        kp / fa * std::max(1.0 - sigma * mbar2, 0.0) * (wr[4] - wl[4]) / (rho_half * c * c);
  const double pl5 = p5(ml, 1.0), pr5 = p5(mr, -1.0);
  const double p_half = pl5 * wl[4] + pr5 * wr[4] - ku * pl5 * pr5 * (wl[0] + wr[0]) * fa * c * (qr - ql);
  const double mass = c * m_half * (m_half > 0.0 ? wl[0] : wr[0]);
  const FlowVector& up = m_half > 0.0 ? wl : wr;
  const double h = gamma / (gamma - 1.0) * up[4] / up[0] + 0.5 * (up[1] * up[1] + up[2] * up[2] + up[3] * up[3]);
  return {mass, mass * up[1] + p_half * n[0], mass * up[2] + p_half * n[1], mass * up[3] + p_half * n[2],
          mass * h + p_half * vn_grid};
}

namespace {

class FunctionFlux final : public ConvectiveFlux {
 public:
  using Kernel = FlowVector (*)(const FlowVector&, const FlowVector&, const Vec3&, double, double,
                                const ConvectiveFluxOptions&);
  FunctionFlux(std::string name, Kernel kernel, ConvectiveFluxOptions options, double gamma)
      : name_(std::move(name)), kernel_(kernel), options_(options), gamma_(gamma) {}
  std::string_view name() const override { return name_; }
  FlowVector flux(const FlowVector& wl, const FlowVector& wr, const Vec3& n, double vn_grid) const override {
    return kernel_(wl, wr, n, vn_grid, gamma_, options_);
  }

 private:
  std::string name_;
  Kernel kernel_;
  ConvectiveFluxOptions options_;
  double gamma_;
};

struct Entry {
  const char* name;
  FunctionFlux::Kernel kernel;
};
constexpr Entry kRegistry[] = {{"roe", roe_flux}, {"ausm+up", ausm_up_flux}};

}  // namespace

std::vector<std::string> convective_flux_names() {
  std::vector<std::string> names;
  for (const Entry& e : kRegistry) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<ConvectiveFlux> make_convective_flux(std::string_view name, const ConvectiveFluxOptions& options,
                                                     double gamma) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument("convective flux options: " + problem);
  for (const Entry& e : kRegistry)
    if (name == e.name) return std::make_unique<FunctionFlux>(e.name, e.kernel, options, gamma);
  std::string names;
  for (const Entry& e : kRegistry) names += std::string(names.empty() ? "" : ", ") + e.name;
  throw std::invalid_argument("unknown convective flux '" + std::string(name) + "' (available: " + names + ")");
}

}  // namespace wingrock::fullorder
