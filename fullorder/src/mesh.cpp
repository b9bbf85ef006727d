#include "wingrock/fullorder/mesh.hpp"
#include "vec3_ops.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <unordered_map>

namespace wingrock::fullorder {

namespace {

using vec3::sub;
using vec3::cross;
using vec3::dot;


std::string where(const Vec3& x) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.6g, %.6g, %.6g)", x[0], x[1], x[2]);
  return buffer;
}

// A face identified by its sorted nodes (triangles padded with -1).
using FaceKey = std::array<Index, 4>;
FaceKey face_key(std::span<const Index> nodes) {
  FaceKey key{-1, -1, -1, -1};
  const std::size_t n = std::min<std::size_t>(nodes.size(), 4);
  for (std::size_t i = 0; i < n; ++i) {  // insertion sort of at most four entries
    std::size_t j = i;
    for (; j > 0 && key[j - 1] > nodes[i]; --j) key[j] = key[j - 1];
    key[j] = nodes[i];
  }
  return key;
}
struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    std::size_t h = 1469598103934665603ull;
    for (Index v : k) h = (h ^ static_cast<std::size_t>(static_cast<std::uint32_t>(v))) * 1099511628211ull;
    return h;
  }
};

const std::vector<int> kTetraFaces[] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
const std::vector<int> kPyramidFaces[] = {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
const std::vector<int> kPrismFaces[] = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
const std::vector<int> kHexaFaces[] = {{0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5},
                                       {2, 3, 7, 6}, {0, 4, 7, 3}, {4, 5, 6, 7}};

}  // namespace

int nodes_per_cell(CellType type) {
  switch (type) {
    case CellType::tetra: return 4;
    case CellType::pyramid: return 5;
    case CellType::prism: return 6;
    case CellType::hexa: return 8;
  }
  return 0;
}

const char* to_string(CellType type) {
  switch (type) {
    case CellType::tetra: return "tetra";
    case CellType::pyramid: return "pyramid";
    case CellType::prism: return "prism";
    case CellType::hexa: return "hexa";
  }
  return "?";
}

std::span<const std::vector<int>> local_faces(CellType type) {
  switch (type) {
    case CellType::tetra: return kTetraFaces;
    case CellType::pyramid: return kPyramidFaces;
    case CellType::prism: return kPrismFaces;
    case CellType::hexa: return kHexaFaces;
  }
  return {};
}

std::span<const Index> Mesh::cell_nodes(Index cell) const {
  const auto c = static_cast<std::size_t>(cell);
  return {cell_node_list_.data() + cell_node_offsets_[c],
          static_cast<std::size_t>(cell_node_offsets_[c + 1] - cell_node_offsets_[c])};
}

std::span<const Index> Mesh::face_nodes(Index face) const {
  const auto f = static_cast<std::size_t>(face);
  return {face_node_list_.data() + face_node_offsets_[f],
          static_cast<std::size_t>(face_node_offsets_[f + 1] - face_node_offsets_[f])};
}

std::size_t Mesh::patch_index(const std::string& name) const {
  std::string names;
  for (std::size_t i = 0; i < patches_.size(); ++i) {
    if (patches_[i].name == name) return i;
    names += (i ? ", " : "") + patches_[i].name;
  }
  throw MeshError("mesh has no boundary patch '" + name + "' (patches: " + names + ")");
}

void Mesh::move_nodes(std::vector<Vec3> nodes) {
  if (nodes.size() != nodes_.size()) throw MeshError("move_nodes: node count changed");
  nodes_ = std::move(nodes);
  compute_geometry();
}

// Faces: triangles fanned around the node average; area vector the sum of the triangles', centroid the
// triangles' centroids weighted by their area projected on the face normal (as OpenFOAM's primitiveMesh).
// Cells: the tetrahedra joining those triangles to the average of the cell's face centroids, so volume and
// centroid are exact for the triangulated polyhedron, warped faces included.
void Mesh::build_cell_faces() {
  const auto nc = static_cast<std::size_t>(num_cells());
  const Index nf = num_faces();
  cell_face_offsets_.assign(nc + 1, 0);
  for (Index f = 0; f < nf; ++f) {
    ++cell_face_offsets_[static_cast<std::size_t>(face_owner(f)) + 1];
    if (face_neighbour(f) >= 0) ++cell_face_offsets_[static_cast<std::size_t>(face_neighbour(f)) + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) cell_face_offsets_[c + 1] += cell_face_offsets_[c];
  cell_face_list_.resize(static_cast<std::size_t>(cell_face_offsets_.back()));
  std::vector<Index> fill(cell_face_offsets_.begin(), cell_face_offsets_.end() - 1);
  for (Index f = 0; f < nf; ++f) {
    cell_face_list_[static_cast<std::size_t>(fill[static_cast<std::size_t>(face_owner(f))]++)] = f;
    if (face_neighbour(f) >= 0) cell_face_list_[static_cast<std::size_t>(fill[static_cast<std::size_t>(face_neighbour(f))]++)] = f;
  }
}

void Mesh::compute_geometry() {
  const Index nf = num_faces(), nc = num_cells();
  face_area_.assign(static_cast<std::size_t>(nf), Vec3{0, 0, 0});
  face_centroid_.assign(static_cast<std::size_t>(nf), Vec3{0, 0, 0});
  for (Index f = 0; f < nf; ++f) {
    const std::span<const Index> fn = face_nodes(f);
    const double count = static_cast<double>(fn.size());
    Vec3 mean{0, 0, 0};
    for (Index n : fn)
      for (int d = 0; d < 3; ++d) mean[d] += nodes_[static_cast<std::size_t>(n)][d] / count;
    Vec3 area{0, 0, 0}, weighted{0, 0, 0};
    std::vector<Vec3> tri_area(fn.size());
    std::vector<Vec3> tri_centre(fn.size());
    for (std::size_t i = 0; i < fn.size(); ++i) {
      const Vec3& a = nodes_[static_cast<std::size_t>(fn[i])];
      const Vec3& b = nodes_[static_cast<std::size_t>(fn[(i + 1) % fn.size()])];
      const Vec3 s = cross(sub(a, mean), sub(b, mean));
      for (int d = 0; d < 3; ++d) {
        tri_area[i][d] = 0.5 * s[d];
        area[d] += 0.5 * s[d];
        tri_centre[i][d] = (a[d] + b[d] + mean[d]) / 3.0;
      }
    }
    const double norm = std::sqrt(dot(area, area));
    double total = 0.0;
    for (std::size_t i = 0; i < fn.size(); ++i) {
      const double w = norm > 0.0 ? dot(tri_area[i], area) / norm : 0.0;
      total += w;
      for (int d = 0; d < 3; ++d) weighted[d] += w * tri_centre[i][d];
    }
    face_area_[static_cast<std::size_t>(f)] = area;
    for (int d = 0; d < 3; ++d)
      face_centroid_[static_cast<std::size_t>(f)][d] = total > 0.0 ? weighted[d] / total : mean[d];
  }

  // Cell centre estimates: averages of their face centroids.
  std::vector<Vec3> estimate(static_cast<std::size_t>(nc), Vec3{0, 0, 0});
  std::vector<int> faces_of(static_cast<std::size_t>(nc), 0);
  auto accumulate = [&](Index cell, const Vec3& x) {
    for (int d = 0; d < 3; ++d) estimate[static_cast<std::size_t>(cell)][d] += x[d];
    ++faces_of[static_cast<std::size_t>(cell)];
  };
  for (Index f = 0; f < nf; ++f) {
    accumulate(face_owner(f), face_centroid_[static_cast<std::size_t>(f)]);
    if (face_neighbour(f) >= 0) accumulate(face_neighbour(f), face_centroid_[static_cast<std::size_t>(f)]);
  }
  for (Index c = 0; c < nc; ++c)
    for (int d = 0; d < 3; ++d) estimate[static_cast<std::size_t>(c)][d] /= faces_of[static_cast<std::size_t>(c)];

  cell_volume_.assign(static_cast<std::size_t>(nc), 0.0);
  cell_centroid_.assign(static_cast<std::size_t>(nc), Vec3{0, 0, 0});
  // Tetrahedra (cell estimate, face mean, a, b) over the face's fan triangles; sign +1 seen from the owner.
  auto add_tetrahedra = [&](Index cell, Index face, const Vec3& mean, double sign) {
    const auto c = static_cast<std::size_t>(cell);
    const std::span<const Index> fn = face_nodes(face);
    for (std::size_t i = 0; i < fn.size(); ++i) {
      const Vec3& a = nodes_[static_cast<std::size_t>(fn[i])];
      const Vec3& b = nodes_[static_cast<std::size_t>(fn[(i + 1) % fn.size()])];
      const double v = sign * dot(cross(sub(a, mean), sub(b, mean)), sub(mean, estimate[c])) / 6.0;
      cell_volume_[c] += v;
      for (int d = 0; d < 3; ++d) cell_centroid_[c][d] += v * 0.25 * (estimate[c][d] + mean[d] + a[d] + b[d]);
    }
  };
  for (Index f = 0; f < nf; ++f) {
    const std::span<const Index> fn = face_nodes(f);
    Vec3 mean{0, 0, 0};
    for (Index n : fn)
      for (int d = 0; d < 3; ++d) mean[d] += nodes_[static_cast<std::size_t>(n)][d] / static_cast<double>(fn.size());
    add_tetrahedra(face_owner(f), f, mean, 1.0);
    if (face_neighbour(f) >= 0) add_tetrahedra(face_neighbour(f), f, mean, -1.0);
  }
  for (Index c = 0; c < nc; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (!(cell_volume_[i] > 0.0))
      throw MeshError("cell " + std::to_string(c) + " (" + to_string(cell_type(c)) + ") near " + where(estimate[i]) +
                      " is inverted or degenerate (volume " + std::to_string(cell_volume_[i]) + ")");
    for (int d = 0; d < 3; ++d) cell_centroid_[i][d] /= cell_volume_[i];
  }
}

MeshBuilder::MeshBuilder(std::vector<Vec3> nodes) : nodes_(std::move(nodes)) {}

Index MeshBuilder::add_cell(CellType type, std::span<const Index> nodes) {
  if (static_cast<int>(nodes.size()) != nodes_per_cell(type))
    throw MeshError(std::string("a ") + to_string(type) + " cell needs " + std::to_string(nodes_per_cell(type)) +
                    " nodes, got " + std::to_string(nodes.size()));
  for (Index n : nodes)
    if (n < 0 || n >= static_cast<Index>(nodes_.size()))
      throw MeshError("cell " + std::to_string(types_.size()) + ": node index " + std::to_string(n) +
                      " out of range (" + std::to_string(nodes_.size()) + " nodes)");
  types_.push_back(type);
  cell_nodes_.insert(cell_nodes_.end(), nodes.begin(), nodes.end());
  cell_offsets_.push_back(static_cast<Index>(cell_nodes_.size()));
  return static_cast<Index>(types_.size() - 1);
}

void MeshBuilder::declare_patch(const std::string& patch) {
  if (std::find(declared_patches_.begin(), declared_patches_.end(), patch) == declared_patches_.end())
    declared_patches_.push_back(patch);
}

void MeshBuilder::add_boundary_face(std::span<const Index> nodes, const std::string& patch) {
  if (nodes.size() < 3 || nodes.size() > 4) throw MeshError("boundary face of patch '" + patch + "' needs 3 or 4 nodes");
  boundary_faces_.emplace_back(nodes.begin(), nodes.end());
  boundary_patch_names_.push_back(patch);
}

Mesh MeshBuilder::build() && {
  struct FaceRecord {
    std::vector<Index> nodes;  // as seen from the owner (outward)
    Index owner = -1;
    Index neighbour = -1;
  };
  std::vector<FaceRecord> faces;
  std::unordered_map<FaceKey, Index, FaceKeyHash> index;
  index.reserve(types_.size() * 4);
  const Index nc = static_cast<Index>(types_.size());
  for (Index c = 0; c < nc; ++c) {
    const Index* cn = cell_nodes_.data() + cell_offsets_[static_cast<std::size_t>(c)];
    for (const std::vector<int>& local : local_faces(types_[static_cast<std::size_t>(c)])) {
      std::vector<Index> fn;
      for (int l : local) fn.push_back(cn[l]);
      const FaceKey key = face_key(fn);
      auto [it, inserted] = index.try_emplace(key, static_cast<Index>(faces.size()));
      if (inserted) {
        faces.push_back({std::move(fn), c, -1});
      } else {
        FaceRecord& face = faces[static_cast<std::size_t>(it->second)];
        if (face.neighbour >= 0)
          throw MeshError("a face of cell " + std::to_string(c) + " is shared by more than two cells (cells " +
                          std::to_string(face.owner) + ", " + std::to_string(face.neighbour) + ", " +
                          std::to_string(c) + ")");
        face.neighbour = c;
      }
    }
  }

  // Boundary faces: every one-sided face must be declared; patches in order of first declaration.
  std::vector<std::string> patch_names;
  std::map<std::string, int> patch_of_name;
  for (const std::string& name : declared_patches_) {
    patch_of_name.emplace(name, static_cast<int>(patch_names.size()));
    patch_names.push_back(name);
  }
  std::vector<int> face_patch(faces.size(), -1);
  for (std::size_t i = 0; i < boundary_faces_.size(); ++i) {
    const std::string& name = boundary_patch_names_[i];
    auto [pit, fresh] = patch_of_name.try_emplace(name, static_cast<int>(patch_names.size()));
    if (fresh) patch_names.push_back(name);
    const auto it = index.find(face_key(boundary_faces_[i]));
    if (it == index.end() || faces[static_cast<std::size_t>(it->second)].neighbour >= 0)
      throw MeshError("declared boundary face " + std::to_string(i) + " of patch '" + name + "' is " +
                      (it == index.end() ? "not a face of any cell" : "an interior face"));
    face_patch[static_cast<std::size_t>(it->second)] = pit->second;
  }

  Mesh mesh;
  mesh.nodes_ = std::move(nodes_);
  mesh.cell_types_ = std::move(types_);
  mesh.cell_node_offsets_ = std::move(cell_offsets_);
  mesh.cell_node_list_ = std::move(cell_nodes_);

  // Interior faces sorted by (owner, neighbour): the upper-triangular order of OpenFOAM, cache friendly
  // for face loops. Then boundary faces by patch, each patch in cell order.
  std::vector<Index> order(faces.size());
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (faces[f].neighbour < 0 && face_patch[f] < 0) {
      Vec3 centre{0, 0, 0};
      for (Index n : faces[f].nodes)
        for (int d = 0; d < 3; ++d) centre[d] += mesh.nodes_[static_cast<std::size_t>(n)][d] / faces[f].nodes.size();
      throw MeshError("boundary face at " + where(centre) + " of cell " + std::to_string(faces[f].owner) +
                      " belongs to no patch");
    }
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) {
    const FaceRecord& fa = faces[static_cast<std::size_t>(a)];
    const FaceRecord& fb = faces[static_cast<std::size_t>(b)];
    const bool ia = fa.neighbour >= 0, ib = fb.neighbour >= 0;
    if (ia != ib) return ia;
    if (ia) return fa.owner != fb.owner ? fa.owner < fb.owner : fa.neighbour < fb.neighbour;
    const int pa = face_patch[static_cast<std::size_t>(a)], pb = face_patch[static_cast<std::size_t>(b)];
    return pa != pb ? pa < pb : fa.owner < fb.owner;
  });
  for (Index f : order) {
    const FaceRecord& face = faces[static_cast<std::size_t>(f)];
    mesh.face_node_list_.insert(mesh.face_node_list_.end(), face.nodes.begin(), face.nodes.end());
    mesh.face_node_offsets_.push_back(static_cast<Index>(mesh.face_node_list_.size()));
    mesh.face_owner_.push_back(face.owner);
    mesh.face_neighbour_.push_back(face.neighbour);
    if (face.neighbour >= 0) ++mesh.num_interior_faces_;
  }
  Index first = mesh.num_interior_faces_;
  for (std::size_t p = 0; p < patch_names.size(); ++p) {
    Index count = 0;
    for (std::size_t f = 0; f < faces.size(); ++f)
      if (face_patch[f] == static_cast<int>(p)) ++count;
    if (count == 0) continue;  // declared but unused (e.g. a block side split into other patches)
    mesh.patches_.push_back({patch_names[p], first, count});
    first += count;
  }
  mesh.build_cell_faces();
  mesh.compute_geometry();
  return mesh;
}

}  // namespace wingrock::fullorder
