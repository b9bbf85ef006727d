#pragma once
// Convective (inviscid) numerical fluxes through a face, chosen by name from the case file:
//   "roe"      Roe's approximate Riemann solver with Harten's entropy fix on the acoustic waves and,
//              optionally, Rieper's low-Mach correction (LM-Roe: the normal-velocity jump in the acoustic
//              dissipation scaled by min(1, M)), which keeps the pressure field right at M ~ 0.07;
//   "ausm+up"  Liou's AUSM+-up (2006) for all speeds, with the reference-Mach cut-off M_inf.
// Both are consistent (F(W, W) = physical flux), conservative (F(L, R, n) = -F(R, L, -n)) and take the
// face's normal grid speed for moving meshes (ALE form; see euler_flux in gas.hpp).
// The kernels are pure: primitive states and a unit normal in, flux per unit area out.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "wingrock/fullorder/gas.hpp"
#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

struct ConvectiveFluxOptions {
  double entropy_fix = 0.1;     // Harten's delta as a fraction of the Roe-averaged sound speed (roe)
  bool low_mach = true;         // Rieper's LM-Roe correction (roe)
  double reference_mach = 0.1;  // M_inf of AUSM+-up's low-Mach scaling (ausm+up); set near the free stream
  std::string validate() const;
};

// Roe flux per unit area. wl, wr primitive; n unit normal (from left to right); vn_grid = face speed along n.
FlowVector roe_flux(const FlowVector& wl, const FlowVector& wr, const Vec3& n, double vn_grid, double gamma,
                    const ConvectiveFluxOptions& options);
// AUSM+-up flux per unit area, same arguments.
FlowVector ausm_up_flux(const FlowVector& wl, const FlowVector& wr, const Vec3& n, double vn_grid, double gamma,
                        const ConvectiveFluxOptions& options);

class ConvectiveFlux {
 public:
  virtual ~ConvectiveFlux() = default;
  virtual std::string_view name() const = 0;
  virtual FlowVector flux(const FlowVector& wl, const FlowVector& wr, const Vec3& n, double vn_grid) const = 0;
};

// The registry: "roe" or "ausm+up". Throws std::invalid_argument listing the names for an unknown one.
std::unique_ptr<ConvectiveFlux> make_convective_flux(std::string_view name, const ConvectiveFluxOptions& options,
                                                     double gamma);
std::vector<std::string> convective_flux_names();

}  // namespace wingrock::fullorder
