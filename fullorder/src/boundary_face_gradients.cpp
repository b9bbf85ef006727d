#include "wingrock/fullorder/boundary_face_gradients.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Dense>

namespace wingrock::fullorder {

namespace {

// Smallest singular value relative to the largest of the scaled, weighted fit matrix below which a face
// gets no operator (the fit would amplify the data's noise more than it gains in truncation).
constexpr double kMinimumRelativeSingularValue = 1e-6;

}  // namespace

BoundaryFaceGradients::BoundaryFaceGradients(const Mesh& mesh, const LeastSquaresGradients& cells,
                                             const std::vector<bool>& fit) {
  const Index ni = mesh.num_interior_faces(), nf = mesh.num_faces();
  const auto nb = static_cast<std::size_t>(nf - ni);
  if (fit.size() != nb) throw MeshError("boundary face gradients: one flag per boundary face expected");
  // Data-carrying boundary faces of each cell.
  std::vector<std::vector<Index>> cell_faces(static_cast<std::size_t>(mesh.num_cells()));
  for (Index f = ni; f < nf; ++f)
    if (fit[static_cast<std::size_t>(f - ni)]) cell_faces[static_cast<std::size_t>(mesh.face_owner(f))].push_back(f - ni);
  const auto centres = mesh.cell_centroids();
  const auto face_centres = mesh.face_centroids();

  offsets_.assign(1, 0);
  std::vector<Index> pts;
  std::vector<Vec3> dx;
  for (std::size_t b = 0; b < nb; ++b) {
    if (!fit[b]) {
      offsets_.push_back(offsets_.back());
      continue;
    }
    const Index f = static_cast<Index>(b) + ni;
    const Index owner = mesh.face_owner(f);
    const Vec3& xf = face_centres[static_cast<std::size_t>(f)];
    pts.clear();
    dx.clear();
    auto add_cell = [&](Index c) {
      pts.push_back(c);
      const Vec3& x = centres[static_cast<std::size_t>(c)];
      dx.push_back({x[0] - xf[0], x[1] - xf[1], x[2] - xf[2]});
      for (Index other : cell_faces[static_cast<std::size_t>(c)]) {
        if (other == static_cast<Index>(b) || std::find(pts.begin(), pts.end(), -1 - other) != pts.end()) continue;
        pts.push_back(-1 - other);
        const Vec3& y = face_centres[static_cast<std::size_t>(other + ni)];
        dx.push_back({y[0] - xf[0], y[1] - xf[1], y[2] - xf[2]});
      }
    };
    add_cell(owner);
    for (Index j : cells.neighbours(owner)) add_cell(j);
    const auto k = static_cast<Eigen::Index>(pts.size());
    bool usable = k >= 9;
    Eigen::MatrixXd map;  // 9 x k: fit coefficients from the data differences
    double length = 0.0;
    if (usable) {
      for (const Vec3& d : dx) length = std::max(length, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
      Eigen::MatrixXd a(k, 9);
      Eigen::VectorXd sqrt_w(k);
      for (Eigen::Index r = 0; r < k; ++r) {
        const Vec3& d = dx[static_cast<std::size_t>(r)];
        const double x = d[0] / length, y = d[1] / length, z = d[2] / length;
        sqrt_w[r] = 1.0 / std::sqrt(x * x + y * y + z * z);
        a.row(r) << x, y, z, 0.5 * x * x, 0.5 * y * y, 0.5 * z * z, x * y, x * z, y * z;
        a.row(r) *= sqrt_w[r];
      }
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
      const Eigen::VectorXd& s = svd.singularValues();
      usable = s[8] > kMinimumRelativeSingularValue * s[0];
      if (usable) {
        const Eigen::MatrixXd pinv = svd.matrixV() * s.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
        map = pinv * sqrt_w.asDiagonal();
      }
    }
    if (!usable) {
      offsets_.push_back(offsets_.back());
      continue;
    }
    for (Eigen::Index r = 0; r < k; ++r) {
      points_.push_back(pts[static_cast<std::size_t>(r)]);
      weights_.push_back({map(0, r) / length, map(1, r) / length, map(2, r) / length});
    }
    offsets_.push_back(static_cast<Index>(points_.size()));
  }
}

FlowGradient BoundaryFaceGradients::compute(Index boundary_face, std::span<const FlowVector> w,
                                            std::span<const FlowVector> boundary_values) const {
  const auto b = static_cast<std::size_t>(boundary_face);
  const FlowVector& anchor = boundary_values[b];
  FlowGradient g{};
  for (Index p = offsets_[b]; p < offsets_[b + 1]; ++p) {
    const Index point = points_[static_cast<std::size_t>(p)];
    const FlowVector& v =
        point >= 0 ? w[static_cast<std::size_t>(point)] : boundary_values[static_cast<std::size_t>(-1 - point)];
    const Vec3& wt = weights_[static_cast<std::size_t>(p)];
    for (int q = 0; q < kFlowVariables; ++q) {
      const double d = v[q] - anchor[q];
      for (int x = 0; x < 3; ++x) g[q][x] += wt[x] * d;
    }
  }
  return g;
}

std::span<const Index> BoundaryFaceGradients::points(Index boundary_face) const {
  const auto b = static_cast<std::size_t>(boundary_face);
  return {points_.data() + offsets_[b], static_cast<std::size_t>(offsets_[b + 1] - offsets_[b])};
}

std::span<const Vec3> BoundaryFaceGradients::weights(Index boundary_face) const {
  const auto b = static_cast<std::size_t>(boundary_face);
  return {weights_.data() + offsets_[b], static_cast<std::size_t>(offsets_[b + 1] - offsets_[b])};
}

}  // namespace wingrock::fullorder
