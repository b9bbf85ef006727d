#include "wingrock/fullorder/grid_motion.hpp"
#include "vec3_ops.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace wingrock::fullorder {

namespace {

using vec3::sub;
using vec3::cross;
using vec3::dot;


Vec3 face_mean(std::span<const Index> fn, std::span<const Vec3> x) {
  const double count = static_cast<double>(fn.size());
  Vec3 mean{0, 0, 0};
  for (Index n : fn)
    for (int d = 0; d < 3; ++d) mean[d] += x[static_cast<std::size_t>(n)][d] / count;
  return mean;
}

void check_positions(const Mesh& mesh, std::span<const Vec3> x, const char* what) {
  if (x.size() != static_cast<std::size_t>(mesh.num_nodes()))
    throw std::invalid_argument(std::string("grid motion: ") + what + " has " + std::to_string(x.size()) +
                                " node positions, the mesh " + std::to_string(mesh.num_nodes()) + " nodes");
}

}  // namespace

std::vector<double> face_swept_volumes(const Mesh& mesh, std::span<const Vec3> from, std::span<const Vec3> to) {
  check_positions(mesh, from, "the start position");
  check_positions(mesh, to, "the end position");
  const Index nf = mesh.num_faces();
  std::vector<double> swept(static_cast<std::size_t>(nf), 0.0);
#pragma omp parallel for schedule(static)
  for (Index f = 0; f < nf; ++f) {
    const std::span<const Index> fn = mesh.face_nodes(f);
    const Vec3 m0 = face_mean(fn, from), m1 = face_mean(fn, to);
    const Vec3 mh{0.5 * (m0[0] + m1[0]), 0.5 * (m0[1] + m1[1]), 0.5 * (m0[2] + m1[2])};
    const Vec3 dm = sub(m1, m0);
    double v = 0.0;
    for (std::size_t i = 0; i < fn.size(); ++i) {
      const auto ia = static_cast<std::size_t>(fn[i]), ib = static_cast<std::size_t>(fn[(i + 1) % fn.size()]);
      const Vec3 &a0 = from[ia], &a1 = to[ia], &b0 = from[ib], &b1 = to[ib];
      const Vec3 ah{0.5 * (a0[0] + a1[0]), 0.5 * (a0[1] + a1[1]), 0.5 * (a0[2] + a1[2])};
      const Vec3 bh{0.5 * (b0[0] + b1[0]), 0.5 * (b0[1] + b1[1]), 0.5 * (b0[2] + b1[2])};
      // Twice the triangle's area vectors at s = 0, 1/2, 1 (the fan triangle (m, a, b) of Mesh's geometry).
      const Vec3 s0 = cross(sub(a0, m0), sub(b0, m0));
      const Vec3 sh = cross(sub(ah, mh), sub(bh, mh));
      const Vec3 s1 = cross(sub(a1, m1), sub(b1, m1));
      const Vec3 da = sub(a1, a0), db = sub(b1, b0);
      const Vec3 mean_displacement{(dm[0] + da[0] + db[0]) / 3.0, (dm[1] + da[1] + db[1]) / 3.0,
                                   (dm[2] + da[2] + db[2]) / 3.0};
      const Vec3 simpson{(s0[0] + 4.0 * sh[0] + s1[0]) / 12.0, (s0[1] + 4.0 * sh[1] + s1[1]) / 12.0,
                         (s0[2] + 4.0 * sh[2] + s1[2]) / 12.0};
      v += dot(mean_displacement, simpson);
    }
    swept[static_cast<std::size_t>(f)] = v;
  }
  return swept;
}

std::vector<Vec3> face_centroids_at(const Mesh& mesh, std::span<const Vec3> x) {
  check_positions(mesh, x, "the position");
  const Index nf = mesh.num_faces();
  std::vector<Vec3> out(static_cast<std::size_t>(nf));
  for (Index f = 0; f < nf; ++f) {
    const std::span<const Index> fn = mesh.face_nodes(f);
    const Vec3 mean = face_mean(fn, x);
    Vec3 area{0, 0, 0};
    std::vector<Vec3> tri_area(fn.size()), tri_centre(fn.size());
    for (std::size_t i = 0; i < fn.size(); ++i) {
      const Vec3& a = x[static_cast<std::size_t>(fn[i])];
      const Vec3& b = x[static_cast<std::size_t>(fn[(i + 1) % fn.size()])];
      const Vec3 s = cross(sub(a, mean), sub(b, mean));
      for (int d = 0; d < 3; ++d) {
        tri_area[i][d] = 0.5 * s[d];
        area[d] += 0.5 * s[d];
        tri_centre[i][d] = (a[d] + b[d] + mean[d]) / 3.0;
      }
    }
    const double norm = std::sqrt(dot(area, area));
    double total = 0.0;
    Vec3 weighted{0, 0, 0};
    for (std::size_t i = 0; i < fn.size(); ++i) {
      const double w = norm > 0.0 ? dot(tri_area[i], area) / norm : 0.0;
      total += w;
      for (int d = 0; d < 3; ++d) weighted[d] += w * tri_centre[i][d];
    }
    for (int d = 0; d < 3; ++d) out[static_cast<std::size_t>(f)][d] = total > 0.0 ? weighted[d] / total : mean[d];
  }
  return out;
}

GridVelocities grid_velocities(const Mesh& mesh, std::span<const Vec3> nodes_n, std::span<const Vec3> nodes_previous,
                               double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("grid_velocities: the time step must be > 0, got " + std::to_string(dt));
  const bool bdf2 = !nodes_previous.empty();
  const Index nf = mesh.num_faces(), ni = mesh.num_interior_faces();
  const std::span<const Vec3> x1 = mesh.nodes();
  std::vector<double> rate = face_swept_volumes(mesh, nodes_n, x1);  // dV(n -> n+1)
  if (bdf2) {
    const std::vector<double> before = face_swept_volumes(mesh, nodes_previous, nodes_n);  // dV(n-1 -> n)
    for (std::size_t f = 0; f < rate.size(); ++f) rate[f] = (1.5 * rate[f] - 0.5 * before[f]) / dt;
  } else {
    for (double& r : rate) r /= dt;
  }
  GridVelocities out;
  out.normal_speeds.resize(static_cast<std::size_t>(nf));
  for (Index f = 0; f < nf; ++f) {
    const Vec3& s = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
    const double area = std::sqrt(dot(s, s));
    if (!(area > 0.0)) {
      const Vec3& c = mesh.face_centroids()[static_cast<std::size_t>(f)];
      throw std::domain_error("grid_velocities: face " + std::to_string(f) + " at (" + std::to_string(c[0]) + ", " +
                              std::to_string(c[1]) + ", " + std::to_string(c[2]) + ") has zero area");
    }
    out.normal_speeds[static_cast<std::size_t>(f)] = rate[static_cast<std::size_t>(f)] / area;
  }
  // Boundary faces: backward difference of the centroids, normal component replaced by vn.
  const std::span<const Vec3> c1 = mesh.face_centroids();
  const std::vector<Vec3> c0 = face_centroids_at(mesh, nodes_n);
  const std::vector<Vec3> cm = bdf2 ? face_centroids_at(mesh, nodes_previous) : std::vector<Vec3>{};
  out.boundary_face_velocities.resize(static_cast<std::size_t>(nf - ni));
  for (Index f = ni; f < nf; ++f) {
    const auto fi = static_cast<std::size_t>(f);
    Vec3 v;
    for (int d = 0; d < 3; ++d)
      v[d] = bdf2 ? (3.0 * c1[fi][d] - 4.0 * c0[fi][d] + cm[fi][d]) / (2.0 * dt) : (c1[fi][d] - c0[fi][d]) / dt;
    const Vec3& s = mesh.face_area_vectors()[fi];
    const double area = std::sqrt(dot(s, s));
    const Vec3 n{s[0] / area, s[1] / area, s[2] / area};
    const double correction = out.normal_speeds[fi] - dot(v, n);
    for (int d = 0; d < 3; ++d) v[d] += correction * n[d];
    out.boundary_face_velocities[static_cast<std::size_t>(f - ni)] = v;
  }
  return out;
}

std::vector<double> gcl_defect(const Mesh& mesh, std::span<const double> normal_speeds, std::span<const double> volumes_n,
                               std::span<const double> volumes_previous, double dt) {
  const Index nc = mesh.num_cells(), nf = mesh.num_faces();
  if (normal_speeds.size() != static_cast<std::size_t>(nf) || volumes_n.size() != static_cast<std::size_t>(nc) ||
      (!volumes_previous.empty() && volumes_previous.size() != static_cast<std::size_t>(nc)))
    throw std::invalid_argument("gcl_defect: one normal speed per face and one volume per cell expected");
  std::vector<double> defect(static_cast<std::size_t>(nc), 0.0);
  for (Index f = 0; f < nf; ++f) {
    const Vec3& s = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
    const double flux = normal_speeds[static_cast<std::size_t>(f)] * std::sqrt(dot(s, s));
    defect[static_cast<std::size_t>(mesh.face_owner(f))] += flux;
    if (mesh.face_neighbour(f) >= 0) defect[static_cast<std::size_t>(mesh.face_neighbour(f))] -= flux;
  }
  const std::span<const double> v1 = mesh.cell_volumes();
  for (std::size_t c = 0; c < defect.size(); ++c)
    defect[c] -= volumes_previous.empty() ? (v1[c] - volumes_n[c]) / dt
                                          : (3.0 * v1[c] - 4.0 * volumes_n[c] + volumes_previous[c]) / (2.0 * dt);
  return defect;
}

}  // namespace wingrock::fullorder
