#pragma once
// CGNS import and export (the CGNS mid-level library, Debian libcgns-dev), so meshes come from
// Pointwise, Gmsh or Centaur and solutions go to ParaView.
//
// Written: one base, one unstructured zone; node coordinates; one element section per cell type (CGNS
// orderings, which are the mesh's own); each boundary patch as its face sections ("<patch>", or
// "<patch>_tri" / "<patch>_quad" when it has both) and a ZoneBC entry (PointList of those face elements,
// GridLocation FaceCenter); optionally a cell-centred FlowSolution. Written atomically (temporary file +
// rename).
// Read: the first unstructured zone of the first base; 3-D sections (TETRA_4, PYRA_5, PENTA_6, HEXA_8,
// MIXED) are cells, 2-D sections (TRI_3, QUAD_4, MIXED) boundary faces. Patches come from ZoneBC entries —
// face element lists or ranges (FaceCenter), or node lists (Vertex: the faces whose nodes all belong to
// it) — and, for faces no BC names, from their section's name. Errors (MeshError) name the file and what
// is wrong: not CGNS, no unstructured zone, unsupported element type, a boundary face no patch covers.

#include <filesystem>
#include <string>
#include <vector>

#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

struct CellField {
  std::string name;            // CGNS SIDS name, e.g. "Density", "VelocityX", "Pressure"
  std::vector<double> values;  // one per cell
};

void write_cgns(const std::filesystem::path& path, const Mesh& mesh, const std::vector<CellField>& solution = {});
Mesh read_cgns(const std::filesystem::path& path);

}  // namespace wingrock::fullorder
