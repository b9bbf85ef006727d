#include "wingrock/fullorder/wall_distance.hpp"
#include "vec3_ops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <nanoflann.hpp>

namespace wingrock::fullorder {

namespace {

using vec3::sub;
using vec3::dot;


// nanoflann's dataset adaptor over the wall face centroids.
struct Centroids {
  std::vector<Vec3> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Centroids>, Centroids, 3, std::size_t>;

}  // namespace

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Closest point by Voronoi regions of the triangle (Ericson 5.1.5).
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  auto at = [&](double v, double w) {
    const Vec3 q{a[0] + v * ab[0] + w * ac[0], a[1] + v * ab[1] + w * ac[1], a[2] + v * ab[2] + w * ac[2]};
    const Vec3 d = sub(p, q);
    return std::sqrt(dot(d, d));
  };
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return at(0.0, 0.0);
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return at(1.0, 0.0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return at(d1 / (d1 - d3), 0.0);
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return at(0.0, 1.0);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return at(0.0, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(1.0 - w, w);
  }
  const double denom = 1.0 / (va + vb + vc);
  return at(vb * denom, vc * denom);
}

std::vector<double> wall_distance(const Mesh& mesh, std::span<const std::size_t> wall_patch_indices) {
  const auto nc = static_cast<std::size_t>(mesh.num_cells());
  std::vector<double> distance(nc, std::numeric_limits<double>::infinity());
  std::vector<Index> faces;
  for (std::size_t p : wall_patch_indices) {
    if (p >= mesh.patches().size())
      throw std::invalid_argument("wall_distance: patch index " + std::to_string(p) + " out of range (the mesh has " +
                                  std::to_string(mesh.patches().size()) + " patches)");
    const BoundaryPatch& patch = mesh.patches()[p];
    for (Index f = patch.first_face; f < patch.first_face + patch.num_faces; ++f) faces.push_back(f);
  }
  if (faces.empty()) return distance;
  Centroids centroids;
  double radius = 0.0;  // largest centroid-to-node distance of any wall face
  for (Index f : faces) {
    const Vec3& xc = mesh.face_centroids()[static_cast<std::size_t>(f)];
    centroids.points.push_back(xc);
    for (Index n : mesh.face_nodes(f)) {
      const Vec3 d = sub(mesh.nodes()[static_cast<std::size_t>(n)], xc);
      radius = std::max(radius, std::sqrt(dot(d, d)));
    }
  }
  Tree tree(3, centroids, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  auto face_distance = [&](const Vec3& p, Index f) {
    const std::span<const Index> nodes = mesh.face_nodes(f);
    const Vec3& a = mesh.nodes()[static_cast<std::size_t>(nodes[0])];
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k + 1 < nodes.size(); ++k)
      best = std::min(best, point_triangle_distance(p, a, mesh.nodes()[static_cast<std::size_t>(nodes[k])],
                                                    mesh.nodes()[static_cast<std::size_t>(nodes[k + 1])]));
    return best;
  };
  const std::size_t k_nearest = std::min<std::size_t>(8, faces.size());
  const auto centres = mesh.cell_centroids();
#pragma omp parallel
  {
    std::vector<std::size_t> index(k_nearest);
    std::vector<double> dist2(k_nearest);
    std::vector<std::pair<std::size_t, double>> matches;
#pragma omp for schedule(dynamic, 256)
    for (std::size_t c = 0; c < nc; ++c) {
      const Vec3& p = centres[c];
      const std::size_t found = tree.knnSearch(p.data(), k_nearest, index.data(), dist2.data());
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < found; ++k) best = std::min(best, face_distance(p, faces[index[k]]));
      // Every face nearer than `best` has its centroid within best + radius.
      const double reach = best + radius;
      matches.clear();
      tree.radiusSearch(p.data(), reach * reach * (1.0 + 1e-12), matches, nanoflann::SearchParams(32, 0.0f, false));
      for (const auto& m : matches) best = std::min(best, face_distance(p, faces[m.first]));
      distance[c] = best;
    }
  }
  return distance;
}

}  // namespace wingrock::fullorder
