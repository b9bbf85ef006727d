#pragma once
// Transfer of a cell-centred solution between two meshes of one domain, for grid sequencing: the state
// reached on a coarser level starts the next finer one (issue 4's time to solution). Piecewise constant
// (injection): each cell of the target takes the value of the source cell that contains its centroid.
// A start, not an interpolation to keep: the finer level's own iterations remove the coarse error.
//
// Contract: both meshes in the same frame. The containing source cell is searched among the
// `candidates` nearest source centroids (nanoflann kd-tree), widened 4x at a time up to 64x, with the
// face test of a convex cell ((x - x_f) . S_f <= 0 on every face, S_f outward); a target centroid that
// none of them contains (a curved boundary between the levels, a point outside the source) takes the
// nearest source cell and is counted in `outside`.

#include <span>
#include <vector>

#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

struct CellTransfer {
  std::vector<Index> donor;  // per target cell, the source cell
  Index outside = 0;         // target cells whose centroid no candidate contains (nearest used)
};

CellTransfer locate_donor_cells(const Mesh& from, const Mesh& to, int candidates = 8);

// values[donor[c]] for every target cell c.
template <class T>
std::vector<T> transfer_cells(const CellTransfer& transfer, std::span<const T> values) {
  std::vector<T> out;
  out.reserve(transfer.donor.size());
  for (Index d : transfer.donor) out.push_back(values[static_cast<std::size_t>(d)]);
  return out;
}

}  // namespace wingrock::fullorder
