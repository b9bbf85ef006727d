#include "wingrock/fullorder/gradients.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace wingrock::fullorder {

namespace {

Vec3 difference(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double weight_of(const Vec3& dx) { return 1.0 / (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]); }

}  // namespace

LeastSquaresGradients::LeastSquaresGradients(const Mesh& mesh, GradientStencil stencil,
                                             const std::vector<bool>& use_boundary_face,
                                             const std::vector<bool>& mirror) {
  const Index nc = mesh.num_cells(), nf = mesh.num_faces(), ni = mesh.num_interior_faces();
  const std::size_t nb = static_cast<std::size_t>(nf - ni);
  if (!use_boundary_face.empty() && use_boundary_face.size() != nb)
    throw MeshError("least-squares gradient: one flag per boundary face expected");
  if (!mirror.empty() && mirror.size() != nb)
    throw MeshError("least-squares gradient: one mirror flag per boundary face expected");
  const auto centres = mesh.cell_centroids();
  const auto face_centroids = mesh.face_centroids();
  // The data point of each boundary face (index f; interior entries unused): the face centroid, or for a
  // mirror face the owner's centre reflected in the face plane.
  std::vector<Vec3> faces(face_centroids.begin(), face_centroids.end());
  mirror_normal_.assign(nb, Vec3{0.0, 0.0, 0.0});
  for (std::size_t b = 0; b < mirror.size(); ++b) {
    if (!mirror[b]) continue;
    const std::size_t f = b + static_cast<std::size_t>(ni);
    const Vec3& s = mesh.face_area_vectors()[f];
    const Vec3& xc = centres[static_cast<std::size_t>(mesh.face_owner(static_cast<Index>(f)))];
    const double a = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    const Vec3 n{s[0] / a, s[1] / a, s[2] / a};
    const double d = (faces[f][0] - xc[0]) * n[0] + (faces[f][1] - xc[1]) * n[1] + (faces[f][2] - xc[2]) * n[2];
    faces[f] = {xc[0] + 2.0 * d * n[0], xc[1] + 2.0 * d * n[1], xc[2] + 2.0 * d * n[2]};
    mirror_normal_[b] = n;
  }

  // Neighbour lists.
  std::vector<std::vector<Index>> lists(static_cast<std::size_t>(nc));
  if (stencil == GradientStencil::face) {
    for (Index f = 0; f < ni; ++f) {
      lists[static_cast<std::size_t>(mesh.face_owner(f))].push_back(mesh.face_neighbour(f));
      lists[static_cast<std::size_t>(mesh.face_neighbour(f))].push_back(mesh.face_owner(f));
    }
  } else {
    std::vector<std::vector<Index>> node_cells(static_cast<std::size_t>(mesh.num_nodes()));
    for (Index c = 0; c < nc; ++c)
      for (Index n : mesh.cell_nodes(c)) node_cells[static_cast<std::size_t>(n)].push_back(c);
    for (Index c = 0; c < nc; ++c) {
      std::vector<Index>& l = lists[static_cast<std::size_t>(c)];
      for (Index n : mesh.cell_nodes(c))
        for (Index other : node_cells[static_cast<std::size_t>(n)])
          if (other != c) l.push_back(other);
      std::sort(l.begin(), l.end());
      l.erase(std::unique(l.begin(), l.end()), l.end());
    }
  }
  cell_boundary_offsets_.assign(static_cast<std::size_t>(nc) + 1, 0);
  for (Index f = ni; f < nf; ++f) ++cell_boundary_offsets_[static_cast<std::size_t>(mesh.face_owner(f)) + 1];
  for (std::size_t c = 0; c < static_cast<std::size_t>(nc); ++c) cell_boundary_offsets_[c + 1] += cell_boundary_offsets_[c];
  cell_boundary_faces_.resize(nb);
  {
    std::vector<Index> fill(cell_boundary_offsets_.begin(), cell_boundary_offsets_.end() - 1);
    for (Index f = ni; f < nf; ++f)
      cell_boundary_faces_[static_cast<std::size_t>(fill[static_cast<std::size_t>(mesh.face_owner(f))]++)] = f - ni;
  }

  offsets_.assign(1, 0);
  boundary_weight_.assign(nb, Vec3{0.0, 0.0, 0.0});
  for (Index c = 0; c < nc; ++c) {
    const auto ci = static_cast<std::size_t>(c);
    const std::vector<Index>& l = lists[ci];
    std::vector<Index> bfaces(cell_boundary_faces_.begin() + cell_boundary_offsets_[ci],
                              cell_boundary_faces_.begin() + cell_boundary_offsets_[ci + 1]);
    auto normal_matrix = [&](bool all_boundary) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (Index j : l) {
        const Vec3 dx = difference(centres[static_cast<std::size_t>(j)], centres[ci]);
        const Eigen::Vector3d d(dx[0], dx[1], dx[2]);
        m += weight_of(dx) * d * d.transpose();
      }
      for (Index b : bfaces) {
        if (!all_boundary && !use_boundary_face.empty() && !use_boundary_face[static_cast<std::size_t>(b)]) continue;
        const Vec3 dx = difference(faces[static_cast<std::size_t>(b + ni)], centres[ci]);
        const Eigen::Vector3d d(dx[0], dx[1], dx[2]);
        m += weight_of(dx) * d * d.transpose();
      }
      return m;
    };
    bool all_boundary = use_boundary_face.empty();
    Eigen::FullPivLU<Eigen::Matrix3d> lu(normal_matrix(all_boundary));
    if (lu.rank() < 3 && !all_boundary) {
      all_boundary = true;
      lu.compute(normal_matrix(true));
    }
    if (lu.rank() < 3)
      throw MeshError("least-squares gradient: cell " + std::to_string(c) +
                      " has too few independent neighbours (normal matrix of rank " + std::to_string(lu.rank()) + ")");
    const Eigen::Matrix3d inverse = lu.inverse();
    auto weight = [&](const Vec3& dx) {
      const Eigen::Vector3d g = inverse * (weight_of(dx) * Eigen::Vector3d(dx[0], dx[1], dx[2]));
      return Vec3{g[0], g[1], g[2]};
    };
    for (Index j : l) {
      neighbours_.push_back(j);
      weights_.push_back(weight(difference(centres[static_cast<std::size_t>(j)], centres[ci])));
    }
    offsets_.push_back(static_cast<Index>(neighbours_.size()));
    for (Index b : bfaces) {
      if (!all_boundary && !use_boundary_face.empty() && !use_boundary_face[static_cast<std::size_t>(b)]) continue;
      boundary_weight_[static_cast<std::size_t>(b)] = weight(difference(faces[static_cast<std::size_t>(b + ni)], centres[ci]));
    }
  }
}

std::span<const Index> LeastSquaresGradients::neighbours(Index cell) const {
  const auto c = static_cast<std::size_t>(cell);
  return {neighbours_.data() + offsets_[c], static_cast<std::size_t>(offsets_[c + 1] - offsets_[c])};
}

std::span<const Vec3> LeastSquaresGradients::weights(Index cell) const {
  const auto c = static_cast<std::size_t>(cell);
  return {weights_.data() + offsets_[c], static_cast<std::size_t>(offsets_[c + 1] - offsets_[c])};
}

void LeastSquaresGradients::compute(const Mesh& mesh, std::span<const FlowVector> w,
                                    std::span<const FlowVector> boundary_values, std::span<FlowGradient> out) const {
  const Index nc = mesh.num_cells();
#pragma omp parallel for schedule(static)
  for (Index c = 0; c < nc; ++c) {
    const auto ci = static_cast<std::size_t>(c);
    FlowGradient g{};
    for (Index k = offsets_[ci]; k < offsets_[ci + 1]; ++k) {
      const FlowVector& wj = w[static_cast<std::size_t>(neighbours_[static_cast<std::size_t>(k)])];
      const Vec3& wt = weights_[static_cast<std::size_t>(k)];
      for (int v = 0; v < kFlowVariables; ++v) {
        const double d = wj[v] - w[ci][v];
        for (int x = 0; x < 3; ++x) g[v][x] += wt[x] * d;
      }
    }
    for (Index k = cell_boundary_offsets_[ci]; k < cell_boundary_offsets_[ci + 1]; ++k) {
      const auto b = static_cast<std::size_t>(cell_boundary_faces_[static_cast<std::size_t>(k)]);
      const Vec3& wt = boundary_weight_[b];
      const Vec3& n = mirror_normal_[b];
      if (n[0] != 0.0 || n[1] != 0.0 || n[2] != 0.0) {
        // Mirror image: the same scalars, the velocity reflected, so only the velocity differs.
        const double qn = w[ci][1] * n[0] + w[ci][2] * n[1] + w[ci][3] * n[2];
        for (int v = 1; v <= 3; ++v) {
          const double d = -2.0 * qn * n[static_cast<std::size_t>(v - 1)];
          for (int x = 0; x < 3; ++x) g[v][x] += wt[x] * d;
        }
        continue;
      }
      for (int v = 0; v < kFlowVariables; ++v) {
        const double d = boundary_values[b][v] - w[ci][v];
        for (int x = 0; x < 3; ++x) g[v][x] += wt[x] * d;
      }
    }
    out[ci] = g;
  }
}

void VenkatakrishnanLimiter::set_geometry(const Mesh& mesh) {
  const auto nc = static_cast<std::size_t>(mesh.num_cells());
  eps2_unit_.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) eps2_unit_[c] = std::pow(k * (std::cbrt(mesh.cell_volumes()[c]) / length), 3);
}

void VenkatakrishnanLimiter::compute(const Mesh& mesh, std::span<const FlowVector> w,
                                     std::span<const FlowVector> boundary_values,
                                     std::span<const FlowGradient> gradients, std::span<FlowVector> out) const {
  const Index ni = mesh.num_interior_faces(), nc = mesh.num_cells();
  if (eps2_unit_.size() != static_cast<std::size_t>(nc))
    throw std::logic_error("VenkatakrishnanLimiter::compute: set_geometry(mesh) was not called for this mesh");
  const auto centres = mesh.cell_centroids();
  const auto faces = mesh.face_centroids();
#pragma omp parallel for schedule(static)
  for (Index ci = 0; ci < nc; ++ci) {
    const auto c = static_cast<std::size_t>(ci);
    const auto cell_faces = mesh.cell_faces(ci);
    // The neighbours' range (face neighbours and boundary face states), including the cell itself.
    FlowVector lo = w[c], hi = w[c];
    for (const Index f : cell_faces) {
      const Index o = mesh.face_owner(f);
      const FlowVector* v = f >= ni ? &boundary_values[static_cast<std::size_t>(f - ni)]
                                    : &w[static_cast<std::size_t>(o == ci ? mesh.face_neighbour(f) : o)];
      for (int q = 0; q < kFlowVariables; ++q) {
        lo[q] = std::min(lo[q], (*v)[q]);
        hi[q] = std::max(hi[q], (*v)[q]);
      }
    }
    FlowVector psi_c{1.0, 1.0, 1.0, 1.0, 1.0};
    for (const Index f : cell_faces) {
      const Vec3 dx = difference(faces[static_cast<std::size_t>(f)], centres[c]);
      for (int v = 0; v < kFlowVariables; ++v) {
        const Vec3& g = gradients[c][v];
        const double d2 = g[0] * dx[0] + g[1] * dx[1] + g[2] * dx[2];
        if (d2 == 0.0) continue;
        const double d1 = d2 > 0.0 ? hi[v] - w[c][v] : lo[v] - w[c][v];
        const double eps2 = eps2_unit_[c] * scale[v] * scale[v];
        // psi = (d1^2 + eps^2 + 2 d1 d2) / (d1^2 + 2 d2^2 + d1 d2 + eps^2)   (d1, d2 of equal sign)
        const double num = (d1 * d1 + eps2) + 2.0 * d1 * d2;
        const double den = d1 * d1 + 2.0 * d2 * d2 + d1 * d2 + eps2;
        const double psi = den > 0.0 ? num / den : 1.0;
        psi_c[v] = std::min(psi_c[v], std::clamp(psi, 0.0, 1.0));
      }
    }
    out[c] = psi_c;
  }
}

}  // namespace wingrock::fullorder
