#include "wingrock/fullorder/block_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace wingrock::fullorder {

std::string BlockMeshSpec::validate() const {
  if (ni < 1 || nj < 1 || nk < 1) return "ni, nj and nk must be >= 1";
  if (!map) return "map must be set";
  for (const std::string& name : patch_names)
    if (name.empty()) return "patch names must not be empty";
  return {};
}

namespace {

// Classifies a face by the lattice sides all its nodes lie on; -1 when interior.
int block_side(const BlockMeshSpec& s, std::span<const Index> face_nodes, Index lattice_nodes) {
  const int nx = s.ni + 1, ny = s.nj + 1;
  int count[6] = {0, 0, 0, 0, 0, 0};
  for (Index n : face_nodes) {
    if (n >= lattice_nodes) return -1;  // pyramid centre
    const int i = n % nx, j = (n / nx) % ny, k = n / (nx * ny);
    count[0] += i == 0;
    count[1] += i == s.ni;
    count[2] += j == 0;
    count[3] += j == s.nj;
    count[4] += k == 0;
    count[5] += k == s.nk;
  }
  for (int side = 0; side < 6; ++side)
    if (count[side] == static_cast<int>(face_nodes.size())) return side;
  return -1;
}

}  // namespace

Mesh block_mesh(const BlockMeshSpec& s) {
  if (const std::string problem = s.validate(); !problem.empty()) throw MeshError("block mesh: " + problem);
  const Index lattice = static_cast<Index>((s.ni + 1) * (s.nj + 1) * (s.nk + 1));
  std::vector<Vec3> nodes;
  nodes.reserve(static_cast<std::size_t>(lattice));
  for (int k = 0; k <= s.nk; ++k)
    for (int j = 0; j <= s.nj; ++j)
      for (int i = 0; i <= s.ni; ++i)
        nodes.push_back(s.map(static_cast<double>(i) / s.ni, static_cast<double>(j) / s.nj,
                              static_cast<double>(k) / s.nk));
  if (s.shape == BlockCellShape::pyramid)
    for (int k = 0; k < s.nk; ++k)
      for (int j = 0; j < s.nj; ++j)
        for (int i = 0; i < s.ni; ++i)
          nodes.push_back(s.map((i + 0.5) / s.ni, (j + 0.5) / s.nj, (k + 0.5) / s.nk));

  MeshBuilder builder(nodes);
  for (const std::string& name : s.patch_names) builder.declare_patch(name);
  std::vector<std::pair<CellType, std::vector<Index>>> cells;
  Index centre = lattice;
  for (int k = 0; k < s.nk; ++k)
    for (int j = 0; j < s.nj; ++j)
      for (int i = 0; i < s.ni; ++i) {
        const Index h[8] = {block_node(s, i, j, k),         block_node(s, i + 1, j, k),
                            block_node(s, i + 1, j + 1, k), block_node(s, i, j + 1, k),
                            block_node(s, i, j, k + 1),     block_node(s, i + 1, j, k + 1),
                            block_node(s, i + 1, j + 1, k + 1), block_node(s, i, j + 1, k + 1)};
        switch (s.shape) {
          case BlockCellShape::hexa:
            cells.push_back({CellType::hexa, {h, h + 8}});
            break;
          case BlockCellShape::prism:  // bottom triangles counter-clockwise seen from +k
            cells.push_back({CellType::prism, {h[0], h[1], h[2], h[4], h[5], h[6]}});
            cells.push_back({CellType::prism, {h[0], h[2], h[3], h[4], h[6], h[7]}});
            break;
          case BlockCellShape::tetra: {
            // Six paths 0 -> 6 along the cube's edges; the orientation of each is fixed below.
            const int paths[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6},
                                     {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
            for (const auto& p : paths) cells.push_back({CellType::tetra, {h[p[0]], h[p[1]], h[p[2]], h[p[3]]}});
            break;
          }
          case BlockCellShape::pyramid:
            for (const std::vector<int>& face : local_faces(CellType::hexa))  // outward (a,b,c,d): base a,d,c,b
              cells.push_back({CellType::pyramid, {h[face[0]], h[face[3]], h[face[2]], h[face[1]], centre}});
            ++centre;
            break;
        }
      }
  // Tetrahedra: orient positively (the CGNS tetra has (p1-p0) x (p2-p0) . (p3-p0) > 0).
  for (auto& [type, cn] : cells) {
    if (type != CellType::tetra) continue;
    const Vec3 &a = nodes[static_cast<std::size_t>(cn[0])], &b = nodes[static_cast<std::size_t>(cn[1])],
               &c = nodes[static_cast<std::size_t>(cn[2])], &d = nodes[static_cast<std::size_t>(cn[3])];
    const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]},
        w{d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    const double triple = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                          u[2] * (v[0] * w[1] - v[1] * w[0]);
    if (triple < 0.0) std::swap(cn[1], cn[2]);
  }
  for (const auto& [type, cn] : cells) {
    builder.add_cell(type, cn);
    for (const std::vector<int>& local : local_faces(type)) {
      std::vector<Index> fn;
      for (int l : local) fn.push_back(cn[static_cast<std::size_t>(l)]);
      const int side = block_side(s, fn, lattice);
      if (side < 0) continue;
      std::string patch = s.patch_names[static_cast<std::size_t>(side)];
      if (s.patch_of_face) {
        Vec3 centre{0.0, 0.0, 0.0};
        for (Index n : fn)
          for (int d = 0; d < 3; ++d) centre[d] += nodes[static_cast<std::size_t>(n)][d] / static_cast<double>(fn.size());
        if (std::string custom = s.patch_of_face(side, centre); !custom.empty()) patch = std::move(custom);
      }
      builder.add_boundary_face(fn, patch);
    }
  }
  return std::move(builder).build();
}

void distort_block_interior(const BlockMeshSpec& s, Mesh& mesh, double fraction, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-fraction, fraction);
  std::vector<Vec3> nodes(mesh.nodes().begin(), mesh.nodes().end());
  const bool flat_k = s.nk == 1;  // one cell thick (2-D): keep the k-planes planar
  for (int k = 0; k <= s.nk; ++k)
    for (int j = 1; j < s.nj; ++j)
      for (int i = 1; i < s.ni; ++i) {
        if (!flat_k && (k == 0 || k == s.nk)) continue;
        const double di = u(rng), dj = u(rng), dk = flat_k ? 0.0 : u(rng);
        const double xi = static_cast<double>(i) / s.ni, eta = static_cast<double>(j) / s.nj,
                     zeta = static_cast<double>(k) / s.nk;
        nodes[static_cast<std::size_t>(block_node(s, i, j, k))] =
            s.map(xi + di / s.ni, eta + dj / s.nj, zeta + dk / s.nk);
      }
  mesh.move_nodes(std::move(nodes));
}

}  // namespace wingrock::fullorder
