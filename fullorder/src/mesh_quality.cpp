#include "wingrock/fullorder/mesh_quality.hpp"
#include "vec3_ops.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace wingrock::fullorder {

namespace {

using vec3::sub;
using vec3::dot;
using vec3::norm;


void update_max(QualityExtreme& e, double value, Index where, const Vec3& x) {
  if (e.where < 0 || value > e.value) e = {value, where, x};
}
void update_min(QualityExtreme& e, double value, Index where, const Vec3& x) {
  if (e.where < 0 || value < e.value) e = {value, where, x};
}

}  // namespace

MeshQuality assess_mesh_quality(const Mesh& mesh) {
  MeshQuality q;
  q.cells = mesh.num_cells();
  q.faces = mesh.num_faces();
  q.boundary_faces = mesh.num_faces() - mesh.num_interior_faces();
  const auto volumes = mesh.cell_volumes();
  const auto centres = mesh.cell_centroids();
  const auto face_centres = mesh.face_centroids();
  const auto areas = mesh.face_area_vectors();
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    update_min(q.min_volume, volumes[static_cast<std::size_t>(c)], c, centres[static_cast<std::size_t>(c)]);
    update_max(q.max_volume, volumes[static_cast<std::size_t>(c)], c, centres[static_cast<std::size_t>(c)]);
  }
  double angle_sum = 0.0;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const auto fi = static_cast<std::size_t>(f);
    const auto o = static_cast<std::size_t>(mesh.face_owner(f));
    const Vec3& s = areas[fi];
    const bool interior = f < mesh.num_interior_faces();
    const Vec3 d = interior ? sub(centres[static_cast<std::size_t>(mesh.face_neighbour(f))], centres[o])
                            : sub(face_centres[fi], centres[o]);
    const double cosine = std::clamp(dot(s, d) / (norm(s) * norm(d)), -1.0, 1.0);
    const double angle = std::acos(cosine) * 180.0 / std::numbers::pi;
    update_max(q.max_non_orthogonality_deg, angle, f, face_centres[fi]);
    if (!interior) continue;
    angle_sum += angle;
    const auto n = static_cast<std::size_t>(mesh.face_neighbour(f));
    const double ratio = std::max(volumes[o], volumes[n]) / std::min(volumes[o], volumes[n]);
    update_max(q.max_volume_ratio, ratio, f, face_centres[fi]);
    // Where the owner-neighbour line meets the face plane: x = c_o + t d, (x - x_f) . s = 0.
    const double t = dot(sub(face_centres[fi], centres[o]), s) / dot(d, s);
    const Vec3 x{centres[o][0] + t * d[0], centres[o][1] + t * d[1], centres[o][2] + t * d[2]};
    update_max(q.max_skewness, norm(sub(x, face_centres[fi])) / norm(d), f, face_centres[fi]);
  }
  if (mesh.num_interior_faces() > 0) q.mean_non_orthogonality_deg = angle_sum / mesh.num_interior_faces();
  return q;
}

std::string MeshQuality::summary() const {
  auto at = [](const QualityExtreme& e) {
    char b[96];
    std::snprintf(b, sizeof b, "(%.4g, %.4g, %.4g)", e.location[0], e.location[1], e.location[2]);
    return std::string(b);
  };
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer,
                "cells %d, faces %d (%d on the boundary)\n"
                "volume            min %.4g m^3 at %s, max %.4g m^3 at %s, neighbour ratio max %.3g at %s\n"
                "non-orthogonality max %.2f deg at face %d %s, mean %.2f deg\n"
                "skewness          max %.3g at face %d %s\n",
                cells, faces, boundary_faces, min_volume.value, at(min_volume).c_str(), max_volume.value,
                at(max_volume).c_str(), max_volume_ratio.value, at(max_volume_ratio).c_str(),
                max_non_orthogonality_deg.value, max_non_orthogonality_deg.where, at(max_non_orthogonality_deg).c_str(),
                mean_non_orthogonality_deg, max_skewness.value, max_skewness.where, at(max_skewness).c_str());
  return buffer;
}

}  // namespace wingrock::fullorder
