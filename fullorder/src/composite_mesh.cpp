#include "wingrock/fullorder/composite_mesh.hpp"

#include <algorithm>
#include <stdexcept>

namespace wingrock::fullorder {

namespace {

std::string names_of(const std::vector<MeshComponent>& components) {
  std::string out;
  for (const auto& c : components) out += (out.empty() ? "'" : ", '") + c.name + "'";
  return out;
}

}  // namespace

std::string CompositeMesh::patch_name(std::string_view component, std::string_view patch) {
  std::string name(component);
  name += component_patch_separator;
  name += patch;
  return name;
}

CompositeMesh::CompositeMesh(std::vector<ComponentMesh> components) {
  if (components.empty()) throw MeshError("composite mesh: no components");
  std::vector<Vec3> nodes;
  for (std::size_t k = 0; k < components.size(); ++k) {
    const auto& c = components[k];
    if (c.name.empty()) throw MeshError("composite mesh: component " + std::to_string(k) + " has an empty name");
    if (c.name.find(component_patch_separator) != std::string::npos)
      throw MeshError("composite mesh: component name '" + c.name + "' contains the separator '" +
                      std::string(1, component_patch_separator) + "'");
    for (std::size_t j = 0; j < k; ++j)
      if (components[j].name == c.name) throw MeshError("composite mesh: duplicate component name '" + c.name + "'");
    if (c.mesh.num_cells() == 0) throw MeshError("composite mesh: component '" + c.name + "' has no cells");
    MeshComponent info;
    info.name = c.name;
    info.first_cell = k == 0 ? 0 : components_.back().first_cell + components_.back().num_cells;
    info.num_cells = c.mesh.num_cells();
    info.first_node = static_cast<Index>(nodes.size());
    info.num_nodes = c.mesh.num_nodes();
    components_.push_back(info);
    nodes.insert(nodes.end(), c.mesh.nodes().begin(), c.mesh.nodes().end());
  }

  MeshBuilder builder(std::move(nodes));
  std::vector<Index> buffer;
  for (std::size_t k = 0; k < components.size(); ++k) {
    const Mesh& m = components[k].mesh;
    const Index offset = components_[k].first_node;
    for (Index c = 0; c < m.num_cells(); ++c) {
      const auto cn = m.cell_nodes(c);
      buffer.assign(cn.begin(), cn.end());
      for (Index& n : buffer) n += offset;
      builder.add_cell(m.cell_type(c), buffer);
    }
  }
  for (std::size_t k = 0; k < components.size(); ++k)
    for (const auto& p : components[k].mesh.patches()) builder.declare_patch(patch_name(components[k].name, p.name));
  for (std::size_t k = 0; k < components.size(); ++k) {
    const Mesh& m = components[k].mesh;
    const Index offset = components_[k].first_node;
    for (const auto& p : m.patches()) {
      const std::string name = patch_name(components[k].name, p.name);
      for (Index f = p.first_face; f < p.first_face + p.num_faces; ++f) {
        const auto fn = m.face_nodes(f);
        buffer.assign(fn.begin(), fn.end());
        for (Index& n : buffer) n += offset;
        builder.add_boundary_face(buffer, name);
      }
    }
  }
  mesh_ = std::move(builder).build();

  // Patch ranges: the builder keeps the declared order, so each component's patches are contiguous.
  const auto& patches = mesh_.patches();
  std::size_t next = 0;
  for (std::size_t k = 0; k < components.size(); ++k) {
    components_[k].first_patch = next;
    const std::string prefix = components[k].name + component_patch_separator;
    while (next < patches.size() && patches[next].name.compare(0, prefix.size(), prefix) == 0) ++next;
    components_[k].num_patches = next - components_[k].first_patch;
  }
  if (next != patches.size()) throw MeshError("composite mesh: patch '" + patches[next].name + "' out of component order");

  cell_component_.resize(static_cast<std::size_t>(mesh_.num_cells()));
  for (std::size_t k = 0; k < components_.size(); ++k)
    std::fill_n(cell_component_.begin() + components_[k].first_cell, components_[k].num_cells, k);
  // No face may join two components (disjoint node ranges make this impossible; checked anyway).
  for (Index f = 0; f < mesh_.num_interior_faces(); ++f)
    if (cell_component_[static_cast<std::size_t>(mesh_.face_owner(f))] !=
        cell_component_[static_cast<std::size_t>(mesh_.face_neighbour(f))])
      throw MeshError("composite mesh: face " + std::to_string(f) + " joins two components");
  reference_ = mesh_;
  placement_.assign(components_.size(), RigidTransform::identity());
}

std::size_t CompositeMesh::component_index(std::string_view name) const {
  for (std::size_t k = 0; k < components_.size(); ++k)
    if (components_[k].name == name) return k;
  throw MeshError("composite mesh: no component '" + std::string(name) + "' (components: " + names_of(components_) + ")");
}

std::size_t CompositeMesh::component_of_cell(Index cell) const {
  if (cell < 0 || cell >= mesh_.num_cells())
    throw MeshError("composite mesh: cell " + std::to_string(cell) + " out of range");
  auto it = std::upper_bound(components_.begin(), components_.end(), cell,
                             [](Index c, const MeshComponent& m) { return c < m.first_cell; });
  return static_cast<std::size_t>(it - components_.begin()) - 1;
}

std::size_t CompositeMesh::patch_index(std::string_view component, std::string_view patch) const {
  component_index(component);  // names the component when unknown
  return mesh_.patch_index(patch_name(component, patch));
}

void CompositeMesh::place_components(std::span<const RigidTransform> to_background) {
  if (to_background.size() != components_.size())
    throw std::invalid_argument("composite mesh: " + std::to_string(to_background.size()) + " placements for " +
                                std::to_string(components_.size()) + " components");
  placement_.assign(to_background.begin(), to_background.end());
  update_nodes();
}

void CompositeMesh::place_component(std::size_t component, const RigidTransform& to_background) {
  if (component >= components_.size())
    throw std::invalid_argument("composite mesh: component index " + std::to_string(component) + " out of range");
  placement_[component] = to_background;
  update_nodes();
}

void CompositeMesh::update_nodes() {
  const auto reference = reference_.nodes();
  std::vector<Vec3> nodes(reference.begin(), reference.end());
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const auto& c = components_[k];
    const auto range = std::span<Vec3>(nodes).subspan(static_cast<std::size_t>(c.first_node), static_cast<std::size_t>(c.num_nodes));
    placement_[k].apply(std::span<const Vec3>(range), range);
  }
  mesh_.move_nodes(std::move(nodes));
}

}  // namespace wingrock::fullorder
