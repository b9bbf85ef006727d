#include "wingrock/fullorder/gradients.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Dense>

namespace wingrock::fullorder {

namespace {

Vec3 difference(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double weight_of(const Vec3& dx) { return 1.0 / (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]); }

}  // namespace

LeastSquaresGradients::LeastSquaresGradients(const Mesh& mesh) {
  const Index nc = mesh.num_cells(), nf = mesh.num_faces(), ni = mesh.num_interior_faces();
  const auto centres = mesh.cell_centroids();
  const auto faces = mesh.face_centroids();
  std::vector<Eigen::Matrix3d> normal(static_cast<std::size_t>(nc), Eigen::Matrix3d::Zero());
  auto add = [&](Index cell, const Vec3& dx) {
    const Eigen::Vector3d d(dx[0], dx[1], dx[2]);
    normal[static_cast<std::size_t>(cell)] += weight_of(dx) * d * d.transpose();
  };
  for (Index f = 0; f < nf; ++f) {
    const Index o = mesh.face_owner(f);
    if (f < ni) {
      const Index n = mesh.face_neighbour(f);
      const Vec3 dx = difference(centres[static_cast<std::size_t>(n)], centres[static_cast<std::size_t>(o)]);
      add(o, dx);
      add(n, Vec3{-dx[0], -dx[1], -dx[2]});
    } else {
      add(o, difference(faces[static_cast<std::size_t>(f)], centres[static_cast<std::size_t>(o)]));
    }
  }
  std::vector<Eigen::Matrix3d> inverse(static_cast<std::size_t>(nc));
  for (Index c = 0; c < nc; ++c) {
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(normal[static_cast<std::size_t>(c)]);
    if (lu.rank() < 3)
      throw MeshError("least-squares gradient: cell " + std::to_string(c) +
                      " has too few independent neighbours (normal matrix of rank " + std::to_string(lu.rank()) + ")");
    inverse[static_cast<std::size_t>(c)] = lu.inverse();
  }
  owner_weight_.resize(static_cast<std::size_t>(nf));
  neighbour_weight_.resize(static_cast<std::size_t>(ni));
  auto weight = [&](Index cell, const Vec3& dx) {
    const Eigen::Vector3d g = inverse[static_cast<std::size_t>(cell)] * (weight_of(dx) * Eigen::Vector3d(dx[0], dx[1], dx[2]));
    return Vec3{g[0], g[1], g[2]};
  };
  for (Index f = 0; f < nf; ++f) {
    const Index o = mesh.face_owner(f);
    if (f < ni) {
      const Index n = mesh.face_neighbour(f);
      const Vec3 dx = difference(centres[static_cast<std::size_t>(n)], centres[static_cast<std::size_t>(o)]);
      owner_weight_[static_cast<std::size_t>(f)] = weight(o, dx);
      neighbour_weight_[static_cast<std::size_t>(f)] = weight(n, Vec3{-dx[0], -dx[1], -dx[2]});
    } else {
      owner_weight_[static_cast<std::size_t>(f)] =
          weight(o, difference(faces[static_cast<std::size_t>(f)], centres[static_cast<std::size_t>(o)]));
    }
  }
}

void LeastSquaresGradients::compute(const Mesh& mesh, std::span<const FlowVector> w,
                                    std::span<const FlowVector> boundary_values, std::span<FlowGradient> out) const {
  const Index nf = mesh.num_faces(), ni = mesh.num_interior_faces();
  for (FlowGradient& g : out)
    for (Vec3& v : g) v = {0.0, 0.0, 0.0};
  for (Index f = 0; f < nf; ++f) {
    const auto o = static_cast<std::size_t>(mesh.face_owner(f));
    const Vec3& wo = owner_weight_[static_cast<std::size_t>(f)];
    if (f < ni) {
      const auto n = static_cast<std::size_t>(mesh.face_neighbour(f));
      const Vec3& wn = neighbour_weight_[static_cast<std::size_t>(f)];
      for (int k = 0; k < kFlowVariables; ++k) {
        const double d = w[n][k] - w[o][k];
        for (int x = 0; x < 3; ++x) {
          out[o][k][x] += wo[x] * d;
          out[n][k][x] -= wn[x] * d;
        }
      }
    } else {
      const FlowVector& b = boundary_values[static_cast<std::size_t>(f - ni)];
      for (int k = 0; k < kFlowVariables; ++k) {
        const double d = b[k] - w[o][k];
        for (int x = 0; x < 3; ++x) out[o][k][x] += wo[x] * d;
      }
    }
  }
}

void VenkatakrishnanLimiter::compute(const Mesh& mesh, std::span<const FlowVector> w,
                                     std::span<const FlowVector> boundary_values,
                                     std::span<const FlowGradient> gradients, std::span<FlowVector> out) const {
  const Index nc = mesh.num_cells(), nf = mesh.num_faces(), ni = mesh.num_interior_faces();
  std::vector<FlowVector> lo(w.begin(), w.end()), hi(w.begin(), w.end());
  auto widen = [&](std::size_t c, const FlowVector& v) {
    for (int k = 0; k < kFlowVariables; ++k) {
      lo[c][k] = std::min(lo[c][k], v[k]);
      hi[c][k] = std::max(hi[c][k], v[k]);
    }
  };
  for (Index f = 0; f < nf; ++f) {
    const auto o = static_cast<std::size_t>(mesh.face_owner(f));
    if (f < ni) {
      const auto n = static_cast<std::size_t>(mesh.face_neighbour(f));
      widen(o, w[n]);
      widen(n, w[o]);
    } else {
      widen(o, boundary_values[static_cast<std::size_t>(f - ni)]);
    }
  }
  for (FlowVector& psi : out) psi.fill(1.0);
  const auto centres = mesh.cell_centroids();
  const auto faces = mesh.face_centroids();
  auto limit = [&](std::size_t c, const Vec3& xf) {
    const double h = std::cbrt(mesh.cell_volumes()[c]) / length;
    const double eps2_unit = std::pow(k * h, 3);
    const Vec3 dx = difference(xf, centres[c]);
    for (int v = 0; v < kFlowVariables; ++v) {
      const Vec3& g = gradients[c][v];
      const double d2 = g[0] * dx[0] + g[1] * dx[1] + g[2] * dx[2];
      if (d2 == 0.0) continue;
      const double d1 = d2 > 0.0 ? hi[c][v] - w[c][v] : lo[c][v] - w[c][v];
      const double eps2 = eps2_unit * scale[v] * scale[v];
      // psi = (d1^2 + eps^2 + 2 d1 d2) / (d1^2 + 2 d2^2 + d1 d2 + eps^2)   (d1, d2 of equal sign)
      const double num = (d1 * d1 + eps2) + 2.0 * d1 * d2;
      const double den = d1 * d1 + 2.0 * d2 * d2 + d1 * d2 + eps2;
      const double psi = den > 0.0 ? num / den : 1.0;
      out[c][v] = std::min(out[c][v], std::clamp(psi, 0.0, 1.0));
    }
  };
  for (Index f = 0; f < nf; ++f) {
    limit(static_cast<std::size_t>(mesh.face_owner(f)), faces[static_cast<std::size_t>(f)]);
    if (f < ni) limit(static_cast<std::size_t>(mesh.face_neighbour(f)), faces[static_cast<std::size_t>(f)]);
  }
  (void)nc;
}

}  // namespace wingrock::fullorder
