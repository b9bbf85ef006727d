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
// The same for the interior-face and cell fits, which act on every face or cell of the mesh: stricter.
// Measured: every fit on the tetrahedral MMS meshes (vertex stencil) has a ratio >= 5.8e-3; the face
// stencil of one hexahedral layer gives its boundary cells 1.8e-4 to 2.4e-4, and with those accepted the
// hexahedral Navier-Stokes MMS diverged at n = 48.
constexpr double kMinimumRelativeSingularValueEverywhere = 1e-3;

// Row of the fit matrix for the offset d (scaled by `length`): [1,] x, y, z, x^2/2, y^2/2, z^2/2, xy, xz, yz.
Eigen::RowVectorXd basis_row(const Vec3& d, double length, bool with_constant) {
  const double x = d[0] / length, y = d[1] / length, z = d[2] / length;
  Eigen::RowVectorXd row(with_constant ? 10 : 9);
  if (with_constant)
    row << 1.0, x, y, z, 0.5 * x * x, 0.5 * y * y, 0.5 * z * z, x * y, x * z, y * z;
  else
    row << x, y, z, 0.5 * x * x, 0.5 * y * y, 0.5 * z * z, x * y, x * z, y * z;
  return row;
}

// Weighted (1 / |dx|^2) least-squares quadratic fit over the points at offsets dx from the fit centre,
// coordinates scaled by length = the largest |dx|: the coefficients (basis_row order) are map * data.
// with_constant: the value at the centre is an unknown (10 coefficients), else it is known and the data
// are differences from it (9). False (no operator) for too few points or a badly conditioned fit.
bool quadratic_fit(const std::vector<Vec3>& dx, bool with_constant, Eigen::MatrixXd& map, double& length,
                   double minimum_ratio = kMinimumRelativeSingularValue) {
  const int unknowns = with_constant ? 10 : 9;
  const auto k = static_cast<Eigen::Index>(dx.size());
  if (k < unknowns) return false;
  length = 0.0;
  for (const Vec3& d : dx) length = std::max(length, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
  if (!(length > 0.0)) return false;
  Eigen::MatrixXd a(k, unknowns);
  Eigen::VectorXd sqrt_w(k);
  for (Eigen::Index r = 0; r < k; ++r) {
    const Vec3& d = dx[static_cast<std::size_t>(r)];
    const double x = d[0] / length, y = d[1] / length, z = d[2] / length;
    sqrt_w[r] = 1.0 / std::sqrt(x * x + y * y + z * z);
    a.row(r) = basis_row(d, length, with_constant);
    a.row(r) *= sqrt_w[r];
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  if (!(s[unknowns - 1] > minimum_ratio * s[0])) return false;
  const Eigen::MatrixXd pinv = svd.matrixV() * s.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  map = pinv * sqrt_w.asDiagonal();
  return true;
}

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
    Eigen::MatrixXd map;  // 9 x k: fit coefficients from the data differences
    double length = 0.0;
    if (!quadratic_fit(dx, false, map, length)) {
      offsets_.push_back(offsets_.back());
      continue;
    }
    for (Eigen::Index r = 0; r < static_cast<Eigen::Index>(pts.size()); ++r) {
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

namespace wingrock::fullorder {

InteriorFaceGradients::InteriorFaceGradients(const Mesh& mesh, const LeastSquaresGradients& cells,
                                             const std::vector<bool>& data_faces, const std::vector<bool>& mirror_faces,
                                             double damping) {
  const Index ni = mesh.num_interior_faces(), nf = mesh.num_faces(), nc = mesh.num_cells();
  const auto nb_faces = static_cast<std::size_t>(nf - ni);
  if (data_faces.size() != nb_faces || (!mirror_faces.empty() && mirror_faces.size() != nb_faces))
    throw MeshError("interior face gradients: one flag per boundary face expected");
  std::vector<std::vector<Index>> cell_faces(static_cast<std::size_t>(nc)), cell_mirrors(static_cast<std::size_t>(nc));
  for (Index f = ni; f < nf; ++f) {
    const auto b = static_cast<std::size_t>(f - ni);
    const auto o = static_cast<std::size_t>(mesh.face_owner(f));
    if (data_faces[b]) cell_faces[o].push_back(f - ni);
    else if (!mirror_faces.empty() && mirror_faces[b]) cell_mirrors[o].push_back(f - ni);
  }
  // The points of every face (serial, O(points) per face with the stamps below), then the fits in parallel.
  std::vector<Index> cell_stamp(static_cast<std::size_t>(nc), -1), face_stamp(nb_faces, -1);
  std::vector<Index> mirror_face;  // per point: the symmetry face it is mirrored in, or -1
  offsets_.assign(1, 0);
  for (Index f = 0; f < ni; ++f) {
    auto add_cell = [&](Index c) {
      if (cell_stamp[static_cast<std::size_t>(c)] == f) return;
      cell_stamp[static_cast<std::size_t>(c)] = f;
      points_.push_back(c);
      mirror_face.push_back(-1);
      for (Index b : cell_faces[static_cast<std::size_t>(c)]) {
        if (face_stamp[static_cast<std::size_t>(b)] == f) continue;
        face_stamp[static_cast<std::size_t>(b)] = f;
        points_.push_back(-1 - b);
        mirror_face.push_back(-1);
      }
      for (Index m : cell_mirrors[static_cast<std::size_t>(c)]) {  // the cell's image in each of its symmetry faces
        points_.push_back(c);
        mirror_face.push_back(m);
      }
    };
    const Index o = mesh.face_owner(f), nb = mesh.face_neighbour(f);
    add_cell(o);  // points_[offsets_[f]] = the owner
    add_cell(nb);
    for (Index j : cells.neighbours(o)) add_cell(j);
    for (Index j : cells.neighbours(nb)) add_cell(j);
    offsets_.push_back(static_cast<Index>(points_.size()));
  }
  weights_.assign(points_.size(), Vec3{0.0, 0.0, 0.0});
  value_weights_.assign(points_.size(), 0.0);
  mirror_normal_.assign(points_.size(), Vec3{0.0, 0.0, 0.0});
  usable_.assign(static_cast<std::size_t>(ni), 0);
  const auto centres = mesh.cell_centroids();
  const auto face_centres = mesh.face_centroids();
  const auto area_vectors = mesh.face_area_vectors();
  auto unit = [](const Vec3& v) {
    const double a = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return Vec3{v[0] / a, v[1] / a, v[2] / a};
  };
  for (std::size_t p = 0; p < points_.size(); ++p)
    if (mirror_face[p] >= 0) mirror_normal_[p] = unit(area_vectors[static_cast<std::size_t>(mirror_face[p] + ni)]);
#pragma omp parallel
  {
    std::vector<Vec3> dx;
#pragma omp for schedule(dynamic, 256)
    for (Index f = 0; f < ni; ++f) {
      const auto begin = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(f)]);
      const auto end = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(f) + 1]);
      const Vec3& xf = face_centres[static_cast<std::size_t>(f)];
      dx.clear();
      std::size_t right = begin;  // position of the neighbour (its own, not mirrored, point)
      const Index nb = mesh.face_neighbour(f);
      for (std::size_t p = begin; p < end; ++p) {
        const Index point = points_[p];
        if (point == nb && mirror_face[p] < 0) right = p;
        Vec3 x = point >= 0 ? centres[static_cast<std::size_t>(point)] : face_centres[static_cast<std::size_t>(-1 - point + ni)];
        if (mirror_face[p] >= 0) {  // reflect the centre in the symmetry face's plane
          const Vec3& xm = face_centres[static_cast<std::size_t>(mirror_face[p] + ni)];
          const Vec3& n = mirror_normal_[p];
          const double dn = (x[0] - xm[0]) * n[0] + (x[1] - xm[1]) * n[1] + (x[2] - xm[2]) * n[2];
          for (int d = 0; d < 3; ++d) x[d] -= 2.0 * dn * n[d];
        }
        dx.push_back({x[0] - xf[0], x[1] - xf[1], x[2] - xf[2]});
      }
      Eigen::MatrixXd map;  // 10 x k
      double length = 0.0;
      if (!quadratic_fit(dx, true, map, length, kMinimumRelativeSingularValueEverywhere)) continue;
      // Damping along n on the misfit r_R - r_L = (W_R - W_o) - (a_R - a_L) . c (the owner's datum is 0).
      const Eigen::RowVectorXd da = basis_row(dx[right - begin], length, true) - basis_row(dx[0], length, true);
      const Eigen::RowVectorXd misfit = -da * map;
      const Vec3 n = unit(area_vectors[static_cast<std::size_t>(f)]);
      const Vec3& xl = centres[static_cast<std::size_t>(mesh.face_owner(f))];
      const Vec3& xr = centres[static_cast<std::size_t>(nb)];
      const double nd = n[0] * (xr[0] - xl[0]) + n[1] * (xr[1] - xl[1]) + n[2] * (xr[2] - xl[2]);
      const double a = nd > 0.0 ? damping / nd : 0.0;
      for (std::size_t p = begin; p < end; ++p) {
        const auto r = static_cast<Eigen::Index>(p - begin);
        const double e = misfit[r] + (p == right ? 1.0 : 0.0);
        value_weights_[p] = map(0, r);
        weights_[p] = {map(1, r) / length + a * e * n[0], map(2, r) / length + a * e * n[1], map(3, r) / length + a * e * n[2]};
      }
      usable_[static_cast<std::size_t>(f)] = 1;
    }
  }
}

FlowGradient InteriorFaceGradients::compute(Index face, std::span<const FlowVector> w,
                                            std::span<const FlowVector> boundary_values, FlowVector& value) const {
  const auto f = static_cast<std::size_t>(face);
  const auto begin = static_cast<std::size_t>(offsets_[f]), end = static_cast<std::size_t>(offsets_[f + 1]);
  const FlowVector& anchor = w[static_cast<std::size_t>(points_[begin])];  // the owner
  FlowGradient g{};
  value = anchor;
  for (std::size_t p = begin + 1; p < end; ++p) {
    const Index point = points_[p];
    FlowVector v = point >= 0 ? w[static_cast<std::size_t>(point)] : boundary_values[static_cast<std::size_t>(-1 - point)];
    const Vec3& m = mirror_normal_[p];
    if (m[0] != 0.0 || m[1] != 0.0 || m[2] != 0.0) {  // mirror image: the velocity reflected
      const double qn = v[1] * m[0] + v[2] * m[1] + v[3] * m[2];
      for (int d = 0; d < 3; ++d) v[1 + d] -= 2.0 * qn * m[d];
    }
    const Vec3& wt = weights_[p];
    const double vw = value_weights_[p];
    for (int q = 0; q < kFlowVariables; ++q) {
      const double d = v[q] - anchor[q];
      value[q] += vw * d;
      for (int x = 0; x < 3; ++x) g[q][x] += wt[x] * d;
    }
  }
  return g;
}

std::span<const Index> InteriorFaceGradients::points(Index face) const {
  const auto f = static_cast<std::size_t>(face);
  return {points_.data() + offsets_[f], static_cast<std::size_t>(offsets_[f + 1] - offsets_[f])};
}

std::span<const Vec3> InteriorFaceGradients::weights(Index face) const {
  const auto f = static_cast<std::size_t>(face);
  return {weights_.data() + offsets_[f], static_cast<std::size_t>(offsets_[f + 1] - offsets_[f])};
}

std::span<const double> InteriorFaceGradients::value_weights(Index face) const {
  const auto f = static_cast<std::size_t>(face);
  return {value_weights_.data() + offsets_[f], static_cast<std::size_t>(offsets_[f + 1] - offsets_[f])};
}

CellQuadraticGradients::CellQuadraticGradients(const Mesh& mesh, const LeastSquaresGradients& cells,
                                               const std::vector<bool>& data_faces, const std::vector<bool>& mirror_faces) {
  const Index ni = mesh.num_interior_faces(), nf = mesh.num_faces(), nc = mesh.num_cells();
  const auto nb_faces = static_cast<std::size_t>(nf - ni);
  if (data_faces.size() != nb_faces || mirror_faces.size() != nb_faces)
    throw MeshError("cell quadratic gradients: one flag per boundary face expected");
  std::vector<std::vector<Index>> cell_faces(static_cast<std::size_t>(nc)), cell_mirrors(static_cast<std::size_t>(nc));
  for (Index f = ni; f < nf; ++f) {
    const auto b = static_cast<std::size_t>(f - ni);
    const auto o = static_cast<std::size_t>(mesh.face_owner(f));
    if (mirror_faces[b]) cell_mirrors[o].push_back(f - ni);
    else if (data_faces[b]) cell_faces[o].push_back(f - ni);
  }
  const auto centres = mesh.cell_centroids();
  const auto face_centres = mesh.face_centroids();
  const auto area_vectors = mesh.face_area_vectors();
  auto unit = [](const Vec3& v) {
    const double a = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return Vec3{v[0] / a, v[1] / a, v[2] / a};
  };
  // Points per cell (the stencil is unique per cell: no duplicates), then the fits in parallel.
  std::vector<Index> mirror_face;
  std::vector<Index> point_offsets(1, 0);
  for (Index c = 0; c < nc; ++c) {
    auto add = [&](Index cell, bool itself) {
      if (!itself) {
        points_.push_back(cell);
        mirror_face.push_back(-1);
      }
      for (Index b : cell_faces[static_cast<std::size_t>(cell)]) {
        points_.push_back(-1 - b);
        mirror_face.push_back(-1);
      }
      for (Index m : cell_mirrors[static_cast<std::size_t>(cell)]) {
        points_.push_back(cell);
        mirror_face.push_back(m);
      }
    };
    add(c, true);
    for (Index j : cells.neighbours(c)) add(j, false);
    point_offsets.push_back(static_cast<Index>(points_.size()));
  }
  weights_.assign(points_.size(), Vec3{0.0, 0.0, 0.0});
  mirror_normal_.assign(points_.size(), Vec3{0.0, 0.0, 0.0});
  for (std::size_t p = 0; p < points_.size(); ++p)
    if (mirror_face[p] >= 0) mirror_normal_[p] = unit(area_vectors[static_cast<std::size_t>(mirror_face[p] + ni)]);
  std::vector<char> usable(static_cast<std::size_t>(nc), 0);
#pragma omp parallel
  {
    std::vector<Vec3> dx;
#pragma omp for schedule(dynamic, 256)
    for (Index c = 0; c < nc; ++c) {
      const auto begin = static_cast<std::size_t>(point_offsets[static_cast<std::size_t>(c)]);
      const auto end = static_cast<std::size_t>(point_offsets[static_cast<std::size_t>(c) + 1]);
      const Vec3& xc = centres[static_cast<std::size_t>(c)];
      dx.clear();
      for (std::size_t p = begin; p < end; ++p) {
        const Index point = points_[p];
        Vec3 x = point >= 0 ? centres[static_cast<std::size_t>(point)] : face_centres[static_cast<std::size_t>(-1 - point + ni)];
        if (mirror_face[p] >= 0) {
          const Vec3& xm = face_centres[static_cast<std::size_t>(mirror_face[p] + ni)];
          const Vec3& n = mirror_normal_[p];
          const double dn = (x[0] - xm[0]) * n[0] + (x[1] - xm[1]) * n[1] + (x[2] - xm[2]) * n[2];
          for (int d = 0; d < 3; ++d) x[d] -= 2.0 * dn * n[d];
        }
        dx.push_back({x[0] - xc[0], x[1] - xc[1], x[2] - xc[2]});
      }
      Eigen::MatrixXd map;  // 9 x k
      double length = 0.0;
      if (!quadratic_fit(dx, false, map, length, kMinimumRelativeSingularValueEverywhere)) continue;
      for (std::size_t p = begin; p < end; ++p) {
        const auto r = static_cast<Eigen::Index>(p - begin);
        weights_[p] = {map(0, r) / length, map(1, r) / length, map(2, r) / length};
      }
      usable[static_cast<std::size_t>(c)] = 1;
    }
  }
  // Keep only the cells with an operator (has() reads an empty range for the others).
  offsets_.assign(1, 0);
  std::size_t kept = 0;
  for (Index c = 0; c < nc; ++c) {
    if (usable[static_cast<std::size_t>(c)])
      for (auto p = static_cast<std::size_t>(point_offsets[static_cast<std::size_t>(c)]);
           p < static_cast<std::size_t>(point_offsets[static_cast<std::size_t>(c) + 1]); ++p, ++kept) {
        points_[kept] = points_[p];
        weights_[kept] = weights_[p];
        mirror_normal_[kept] = mirror_normal_[p];
      }
    offsets_.push_back(static_cast<Index>(kept));
  }
  points_.resize(kept);
  weights_.resize(kept);
  mirror_normal_.resize(kept);
}

void CellQuadraticGradients::compute(std::span<const FlowVector> w, std::span<const FlowVector> boundary_values,
                                     std::span<FlowGradient> out) const {
  const auto nc = static_cast<Index>(offsets_.size()) - 1;
#pragma omp parallel for schedule(static)
  for (Index c = 0; c < nc; ++c) {
    const auto ci = static_cast<std::size_t>(c);
    if (offsets_[ci + 1] == offsets_[ci]) continue;
    const FlowVector& anchor = w[ci];
    FlowGradient g{};
    for (auto p = static_cast<std::size_t>(offsets_[ci]); p < static_cast<std::size_t>(offsets_[ci + 1]); ++p) {
      const Index point = points_[p];
      FlowVector v = point >= 0 ? w[static_cast<std::size_t>(point)] : boundary_values[static_cast<std::size_t>(-1 - point)];
      const Vec3& m = mirror_normal_[p];
      if (m[0] != 0.0 || m[1] != 0.0 || m[2] != 0.0) {
        const double qn = v[1] * m[0] + v[2] * m[1] + v[3] * m[2];
        for (int d = 0; d < 3; ++d) v[1 + d] -= 2.0 * qn * m[d];
      }
      const Vec3& wt = weights_[p];
      for (int q = 0; q < kFlowVariables; ++q) {
        const double d = v[q] - anchor[q];
        for (int x = 0; x < 3; ++x) g[q][x] += wt[x] * d;
      }
    }
    out[ci] = g;
  }
}

}  // namespace wingrock::fullorder
