#pragma once
// Mesh: an unstructured, cell-centred, face-based polyhedral mesh (the layout of OpenFOAM's polyMesh).
//
// Storage: nodes; cells as node lists with a type (tetra, pyramid, prism, hexa; CGNS node orderings);
// faces as node lists with an owner cell and, for interior faces, a neighbour cell. Interior faces come
// first; boundary faces follow, grouped by patch. A face's node order makes its area vector point out of
// its owner (into the neighbour). Geometry (face area vectors and centroids, cell volumes and centroids) is
// computed once when the mesh is built, by the same triangulation for both sides of a face, so the area
// vectors of every closed cell sum to zero to round-off (free-stream preservation rests on this).
//
// A mesh is immutable once built (MeshBuilder::build); moving meshes (issue 5) keep topology and update
// node positions through Mesh::move_nodes, which recomputes the geometry.

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace wingrock::fullorder {

using Index = std::int32_t;
using Vec3 = std::array<double, 3>;

enum class CellType : std::uint8_t { tetra = 0, pyramid = 1, prism = 2, hexa = 3 };
int nodes_per_cell(CellType type);
const char* to_string(CellType type);

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BoundaryPatch {
  std::string name;
  Index first_face = 0;  // into the face arrays
  Index num_faces = 0;
};

class Mesh {
 public:
  Index num_nodes() const { return static_cast<Index>(nodes_.size()); }
  Index num_cells() const { return static_cast<Index>(cell_types_.size()); }
  Index num_faces() const { return static_cast<Index>(face_owner_.size()); }
  Index num_interior_faces() const { return num_interior_faces_; }

  std::span<const Vec3> nodes() const { return nodes_; }
  CellType cell_type(Index cell) const { return cell_types_[static_cast<std::size_t>(cell)]; }
  std::span<const Index> cell_nodes(Index cell) const;
  std::span<const Index> face_nodes(Index face) const;
  Index face_owner(Index face) const { return face_owner_[static_cast<std::size_t>(face)]; }
  // The neighbour cell of an interior face; -1 for a boundary face.
  Index face_neighbour(Index face) const { return face_neighbour_[static_cast<std::size_t>(face)]; }
  std::span<const Index> owners() const { return face_owner_; }
  std::span<const Index> neighbours() const { return face_neighbour_; }
  // The faces of a cell (interior and boundary), in increasing face index; built once with the mesh.
  std::span<const Index> cell_faces(Index cell) const {
    const auto c = static_cast<std::size_t>(cell);
    return std::span<const Index>(cell_face_list_).subspan(static_cast<std::size_t>(cell_face_offsets_[c]),
                                                           static_cast<std::size_t>(cell_face_offsets_[c + 1] - cell_face_offsets_[c]));
  }

  const std::vector<BoundaryPatch>& patches() const { return patches_; }
  // Index into patches() by name; throws MeshError listing the names when absent.
  std::size_t patch_index(const std::string& name) const;

  // Geometry.
  std::span<const Vec3> face_area_vectors() const { return face_area_; }  // |S| = area, out of the owner
  std::span<const Vec3> face_centroids() const { return face_centroid_; }
  std::span<const double> cell_volumes() const { return cell_volume_; }
  std::span<const Vec3> cell_centroids() const { return cell_centroid_; }

  // Replaces the node positions (same count and topology) and recomputes the geometry. Throws MeshError
  // naming the cell and its centroid if any cell volume becomes non-positive.
  void move_nodes(std::vector<Vec3> nodes);

 private:
  friend class MeshBuilder;
  void compute_geometry();
  void build_cell_faces();

  std::vector<Vec3> nodes_;
  std::vector<CellType> cell_types_;
  std::vector<Index> cell_node_offsets_{0};
  std::vector<Index> cell_node_list_;
  std::vector<Index> face_node_offsets_{0};
  std::vector<Index> face_node_list_;
  std::vector<Index> face_owner_, face_neighbour_;
  std::vector<Index> cell_face_offsets_{0}, cell_face_list_;  // CSR of cell_faces()
  Index num_interior_faces_ = 0;
  std::vector<BoundaryPatch> patches_;

  std::vector<Vec3> face_area_, face_centroid_, cell_centroid_;
  std::vector<double> cell_volume_;
};

// Builds a Mesh from nodes, cells and named boundary faces. Faces are found by matching the cells' local
// faces (as unordered node sets); a face shared by two cells is interior, a face of one cell must be a
// declared boundary face. Errors (MeshError) name the offending cell or face and its position: an
// inverted or degenerate cell (non-positive volume), a face shared by more than two cells, an undeclared
// boundary face, a declared boundary face that is not on the boundary, a node index out of range.
class MeshBuilder {
 public:
  explicit MeshBuilder(std::vector<Vec3> nodes);
  Index add_cell(CellType type, std::span<const Index> nodes);  // CGNS node order
  // Fixes the position of a patch in Mesh::patches(); patches not declared follow in order of first use.
  // A declared patch that receives no face is left out.
  void declare_patch(const std::string& patch);
  // Declares the boundary face with these nodes (any order, any rotation) as part of `patch`.
  void add_boundary_face(std::span<const Index> nodes, const std::string& patch);
  Mesh build() &&;

 private:
  std::vector<Vec3> nodes_;
  std::vector<CellType> types_;
  std::vector<Index> cell_offsets_{0};
  std::vector<Index> cell_nodes_;
  std::vector<std::vector<Index>> boundary_faces_;
  std::vector<std::string> boundary_patch_names_;  // parallel to boundary_faces_
  std::vector<std::string> declared_patches_;
};

// Local faces of a cell type as node positions within the cell (CGNS orderings), ordered so that the
// right-hand rule gives the outward normal.
std::span<const std::vector<int>> local_faces(CellType type);

}  // namespace wingrock::fullorder
