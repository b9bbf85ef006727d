#include "overset_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace wingrock::fullorder::overset {

namespace {

Vec3 normalized(const Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

// Moller-Trumbore: does the ray p + t d, t > 0, cross the triangle?
bool ray_hits(const Vec3& p, const Vec3& d, const std::array<Vec3, 3>& tri) {
  const Vec3 e1 = sub(tri[1], tri[0]), e2 = sub(tri[2], tri[0]);
  const Vec3 h = cross(d, e2);
  const double det = dot(e1, h);
  if (std::abs(det) < 1e-300) return false;
  const double inv = 1.0 / det;
  const Vec3 s = sub(p, tri[0]);
  const double u = inv * dot(s, h);
  if (u < 0.0 || u > 1.0) return false;
  const Vec3 q = cross(s, e1);
  const double v = inv * dot(d, q);
  if (v < 0.0 || u + v > 1.0) return false;
  return inv * dot(e2, q) > 0.0;
}

}  // namespace

WallSurface::WallSurface(const Mesh& mesh, std::span<const Index> faces) {
  const auto nodes = mesh.nodes();
  for (Index f : faces) {
    const auto fn = mesh.face_nodes(f);
    for (std::size_t k = 1; k + 1 < fn.size(); ++k)
      triangles_.push_back({nodes[static_cast<std::size_t>(fn[0])], nodes[static_cast<std::size_t>(fn[k])],
                            nodes[static_cast<std::size_t>(fn[k + 1])]});
  }
  if (triangles_.empty()) return;
  lower_ = upper_ = triangles_[0][0];
  for (const auto& t : triangles_)
    for (const Vec3& x : t)
      for (int d = 0; d < 3; ++d) {
        lower_[d] = std::min(lower_[d], x[d]);
        upper_[d] = std::max(upper_[d], x[d]);
      }
  direction_ = normalized({0.0007071067811865476, 0.0005773502691896258, 1.0});
  e1_ = normalized(cross(direction_, {0.0, 1.0, 0.0}));
  e2_ = cross(direction_, e1_);
  // Bins over the projected bounding box, about two triangles per bin, shaped like the projection.
  double umin = std::numeric_limits<double>::infinity(), umax = -umin, vmin = umin, vmax = -umin;
  for (const auto& t : triangles_)
    for (const Vec3& x : t) {
      umin = std::min(umin, dot(x, e1_));
      umax = std::max(umax, dot(x, e1_));
      vmin = std::min(vmin, dot(x, e2_));
      vmax = std::max(vmax, dot(x, e2_));
    }
  const double lu = std::max(umax - umin, 1e-12), lv = std::max(vmax - vmin, 1e-12);
  const double bins = std::max(1.0, 0.5 * static_cast<double>(triangles_.size()));
  const double cell = std::sqrt(lu * lv / bins);
  nu_ = std::clamp(static_cast<int>(lu / cell), 1, 4096);
  nv_ = std::clamp(static_cast<int>(lv / cell), 1, 4096);
  u0_ = umin;
  v0_ = vmin;
  du_ = lu / nu_;
  dv_ = lv / nv_;
  std::vector<std::array<int, 4>> ranges(triangles_.size());
  bin_offsets_.assign(static_cast<std::size_t>(nu_ * nv_ + 1), 0);
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, b0 = a0, b1 = -a0;
    for (const Vec3& x : triangles_[i]) {
      a0 = std::min(a0, dot(x, e1_));
      a1 = std::max(a1, dot(x, e1_));
      b0 = std::min(b0, dot(x, e2_));
      b1 = std::max(b1, dot(x, e2_));
    }
    const double pad = 1e-9 * std::max(lu, lv);
    ranges[i] = {std::clamp(static_cast<int>((a0 - pad - u0_) / du_), 0, nu_ - 1),
                 std::clamp(static_cast<int>((a1 + pad - u0_) / du_), 0, nu_ - 1),
                 std::clamp(static_cast<int>((b0 - pad - v0_) / dv_), 0, nv_ - 1),
                 std::clamp(static_cast<int>((b1 + pad - v0_) / dv_), 0, nv_ - 1)};
    for (int iu = ranges[i][0]; iu <= ranges[i][1]; ++iu)
      for (int iv = ranges[i][2]; iv <= ranges[i][3]; ++iv) ++bin_offsets_[static_cast<std::size_t>(iu * nv_ + iv + 1)];
  }
  for (std::size_t b = 1; b < bin_offsets_.size(); ++b) bin_offsets_[b] += bin_offsets_[b - 1];
  bin_triangles_.resize(static_cast<std::size_t>(bin_offsets_.back()));
  std::vector<int> fill(bin_offsets_.begin(), bin_offsets_.end() - 1);
  for (std::size_t i = 0; i < triangles_.size(); ++i)
    for (int iu = ranges[i][0]; iu <= ranges[i][1]; ++iu)
      for (int iv = ranges[i][2]; iv <= ranges[i][3]; ++iv)
        bin_triangles_[static_cast<std::size_t>(fill[static_cast<std::size_t>(iu * nv_ + iv)]++)] = static_cast<int>(i);
}

bool WallSurface::inside(const Vec3& p) const {
  if (triangles_.empty()) return false;
  for (int d = 0; d < 3; ++d)
    if (p[d] < lower_[d] || p[d] > upper_[d]) return false;
  const double u = dot(p, e1_), v = dot(p, e2_);
  const int iu = static_cast<int>(std::floor((u - u0_) / du_)), iv = static_cast<int>(std::floor((v - v0_) / dv_));
  if (iu < 0 || iu >= nu_ || iv < 0 || iv >= nv_) return false;
  const auto b = static_cast<std::size_t>(iu * nv_ + iv);
  int crossings = 0;
  for (int k = bin_offsets_[b]; k < bin_offsets_[b + 1]; ++k)
    if (ray_hits(p, direction_, triangles_[static_cast<std::size_t>(bin_triangles_[static_cast<std::size_t>(k)])])) ++crossings;
  return crossings % 2 == 1;
}

namespace {

// Minimum-norm least-squares weights: u(target) ~ sum_j w_j u_j with w = A (A^T A)^-1 b for the basis
// rows of A (one per point) and b the basis at the target; empty when A^T A is (nearly) singular.
template <int K, class Basis>
std::vector<double> least_squares_weights(std::span<const Vec3> centroids, std::span<const Index> points,
                                          const Vec3& target, Basis basis) {
  const std::size_t n = points.size();
  if (n < static_cast<std::size_t>(K)) return {};
  const Vec3& x0 = centroids[static_cast<std::size_t>(points[0])];
  double scale = 0.0;
  for (Index j : points) {
    const Vec3 d = sub(centroids[static_cast<std::size_t>(j)], x0);
    scale = std::max(scale, std::sqrt(dot(d, d)));
  }
  if (!(scale > 0.0)) return {};
  auto scaled = [&](const Vec3& x) {
    const Vec3 d = sub(x, x0);
    return Vec3{d[0] / scale, d[1] / scale, d[2] / scale};
  };
  Eigen::Matrix<double, Eigen::Dynamic, K> a(static_cast<Eigen::Index>(n), K);
  for (std::size_t j = 0; j < n; ++j) a.row(static_cast<Eigen::Index>(j)) = basis(scaled(centroids[static_cast<std::size_t>(points[j])]));
  const Eigen::Matrix<double, K, K> m = a.transpose() * a;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, K, K>> eig(m);
  if (eig.eigenvalues()[0] < 1e-10 * eig.eigenvalues()[K - 1]) return {};
  const Eigen::Matrix<double, K, 1> z = m.ldlt().solve(basis(scaled(target)).transpose());
  const Eigen::VectorXd w = a * z;
  return std::vector<double>(w.data(), w.data() + n);
}

}  // namespace

std::vector<double> linear_least_squares_weights(std::span<const Vec3> centroids, std::span<const Index> points,
                                                 const Vec3& target) {
  return least_squares_weights<4>(centroids, points, target, [](const Vec3& d) {
    return Eigen::Matrix<double, 1, 4>(1.0, d[0], d[1], d[2]);
  });
}

std::vector<double> quadratic_least_squares_weights(std::span<const Vec3> centroids, std::span<const Index> points,
                                                    const Vec3& target) {
  return least_squares_weights<10>(centroids, points, target, [](const Vec3& d) {
    Eigen::Matrix<double, 1, 10> row;
    row << 1.0, d[0], d[1], d[2], d[0] * d[0], d[1] * d[1], d[2] * d[2], d[0] * d[1], d[1] * d[2], d[0] * d[2];
    return row;
  });
}

}  // namespace wingrock::fullorder::overset
