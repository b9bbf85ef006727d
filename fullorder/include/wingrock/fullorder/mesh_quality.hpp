#pragma once
// Mesh quality report: the measures that decide whether the finite-volume discretisation keeps its
// accuracy on a mesh, with where the worst of each sits.
//   volume             min / max cell volume and the largest ratio of neighbouring volumes
//   non-orthogonality  angle between a face normal and the owner-to-neighbour (or owner-to-face) vector,
//                      deg (0 on orthogonal meshes; the face-gradient correction degrades beyond ~70)
//   skewness           distance from the face centroid to where the owner-to-neighbour line crosses the
//                      face plane, over |d| (0 when the line passes through the centroid)
// (OpenFOAM's checkMesh definitions of non-orthogonality and skewness.)

#include <string>

#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

struct QualityExtreme {
  double value = 0.0;
  Index where = -1;     // cell or face index
  Vec3 location{0, 0, 0};
};

struct MeshQuality {
  Index cells = 0, faces = 0, boundary_faces = 0;
  QualityExtreme min_volume, max_volume;        // cells
  QualityExtreme max_volume_ratio;              // interior faces (larger / smaller neighbour volume)
  QualityExtreme max_non_orthogonality_deg;     // faces
  double mean_non_orthogonality_deg = 0.0;      // interior faces
  QualityExtreme max_skewness;                  // interior faces
  std::string summary() const;                  // multi-line, human readable
};

MeshQuality assess_mesh_quality(const Mesh& mesh);

}  // namespace wingrock::fullorder
