#pragma once
// CompositeMesh: several component meshes (a near-body grid, a Cartesian background, flap grids ...) merged
// into ONE Mesh, so the residual, the Jacobian, the solver, checkpoints and CGNS work on an overset case
// unchanged. The overset assembly (overset_assembly.hpp) decides which cells are solved for.
//
// Layout: components keep their order; component k owns the contiguous ranges
//   cells [first_cell, first_cell + num_cells), nodes [first_node, first_node + num_nodes),
//   patches [first_patch, first_patch + num_patches) of mesh().patches(),
// with cells and nodes in the component's own order (global = first + local). No face joins two
// components: every face of the composite belongs to one component.
// Patch names: "<component>:<patch>" (separator ':', component_patch_separator), e.g. "wing:wing",
// "wing:farfield", "background:farfield" (':' because CGNS node names and OpenFOAM words may not hold
// '/'). Component names are non-empty and contain no ':'.
//
// Motion: the nodes given at construction are each component's reference positions (its own frame). A
// component is placed by a rigid transform reference -> current (background frame), e.g. from the motion
// tree; place_components moves the composite's nodes through Mesh::move_nodes (geometry recomputed).
// Rigid placement keeps every cell's shape, so the overset assembly searches donors in each component's
// reference frame and never rebuilds its trees.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wingrock/fullorder/mesh.hpp"
#include "wingrock/fullorder/rigid_transform.hpp"

namespace wingrock::fullorder {

inline constexpr char component_patch_separator = ':';

struct MeshComponent {
  std::string name;
  Index first_cell = 0, num_cells = 0;
  Index first_node = 0, num_nodes = 0;
  std::size_t first_patch = 0, num_patches = 0;  // into mesh().patches()
  bool contains_cell(Index cell) const { return cell >= first_cell && cell < first_cell + num_cells; }
};

struct ComponentMesh {
  std::string name;  // non-empty, no ':', unique
  Mesh mesh;         // in the component's reference frame
};

class CompositeMesh {
 public:
  // Throws MeshError naming the component for an empty, duplicate or ':'-containing name or an empty mesh.
  explicit CompositeMesh(std::vector<ComponentMesh> components);

  // The merged mesh at the current placement. Its address is stable for the lifetime of the composite
  // (FlowResidual may hold it).
  const Mesh& mesh() const { return mesh_; }
  const std::vector<MeshComponent>& components() const { return components_; }
  std::size_t num_components() const { return components_.size(); }
  // Index of a component by name; throws MeshError listing the names when absent.
  std::size_t component_index(std::string_view name) const;
  // The component owning a cell (binary search over the ranges).
  std::size_t component_of_cell(Index cell) const;
  std::span<const std::size_t> cell_components() const { return cell_component_; }  // one per cell

  // The global patch name of a component's patch: "<component>/<patch>".
  static std::string patch_name(std::string_view component, std::string_view patch);
  // Index into mesh().patches() of a component's patch given by its local name; throws MeshError.
  std::size_t patch_index(std::string_view component, std::string_view patch) const;

  // Reference (component-frame) node positions, one per composite node, and the reference geometry of the
  // merged mesh (a Mesh at the reference placement: cell centroids, volumes, face planes for the donor
  // search in component frames).
  const Mesh& reference_mesh() const { return reference_; }

  // Places every component: x = to_background[k] (x_ref) for the nodes of component k; one transform per
  // component. Throws std::invalid_argument for a wrong count; MeshError from Mesh::move_nodes.
  void place_components(std::span<const RigidTransform> to_background);
  // Places one component, the others stay where they are.
  void place_component(std::size_t component, const RigidTransform& to_background);
  // The current placement of each component (identity at construction).
  const std::vector<RigidTransform>& placements() const { return placement_; }

 private:
  void update_nodes();

  Mesh reference_;
  Mesh mesh_;
  std::vector<MeshComponent> components_;
  std::vector<std::size_t> cell_component_;
  std::vector<RigidTransform> placement_;
};

}  // namespace wingrock::fullorder
