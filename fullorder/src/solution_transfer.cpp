#include "wingrock/fullorder/solution_transfer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "centroid_tree.hpp"

namespace wingrock::fullorder {

namespace {

bool contains(const Mesh& mesh, Index cell, const Vec3& x) {
  const auto areas = mesh.face_area_vectors();
  const auto centres = mesh.face_centroids();
  for (Index f : mesh.cell_faces(cell)) {
    const Vec3& s = areas[static_cast<std::size_t>(f)];
    const Vec3& xf = centres[static_cast<std::size_t>(f)];
    const double sign = mesh.face_owner(f) == cell ? 1.0 : -1.0;
    const double along = sign * ((x[0] - xf[0]) * s[0] + (x[1] - xf[1]) * s[1] + (x[2] - xf[2]) * s[2]);
    const double size = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    // Tolerance 1e-9 |S| sqrt|S| (a volume, like `along`): a point on a shared face belongs to both cells.
    if (along > 1e-9 * size * std::sqrt(size)) return false;
  }
  return true;
}

}  // namespace

CellTransfer locate_donor_cells(const Mesh& from, const Mesh& to, int candidates) {
  if (from.num_cells() == 0) throw std::invalid_argument("locate_donor_cells: the source mesh has no cells");
  if (candidates < 1) throw std::invalid_argument("locate_donor_cells: candidates must be >= 1");
  detail::CentroidView points{from.cell_centroids()};
  detail::CentroidTree tree(3, points, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const auto n = static_cast<std::size_t>(from.num_cells());
  const std::size_t first = std::min<std::size_t>(static_cast<std::size_t>(candidates), n);
  const std::size_t last = std::min<std::size_t>(64 * first, n);  // skinny cells: widen the search before giving up
  CellTransfer result;
  result.donor.resize(static_cast<std::size_t>(to.num_cells()));
  Index outside = 0;
#pragma omp parallel for schedule(static) reduction(+ : outside)
  for (Index c = 0; c < to.num_cells(); ++c) {
    const Vec3& x = to.cell_centroids()[static_cast<std::size_t>(c)];
    std::vector<std::size_t> index(last);
    std::vector<double> distance(last);
    Index donor = -1;
    std::size_t searched = 0;
    for (std::size_t k = first; donor < 0; k = std::min(4 * k, last)) {
      const std::size_t found = tree.knnSearch(x.data(), k, index.data(), distance.data());
      for (std::size_t j = searched; j < found && donor < 0; ++j)
        if (contains(from, static_cast<Index>(index[j]), x)) donor = static_cast<Index>(index[j]);
      searched = found;
      if (k == last) break;
    }
    if (donor < 0) {
      donor = static_cast<Index>(index[0]);
      ++outside;
    }
    result.donor[static_cast<std::size_t>(c)] = donor;
  }
  result.outside = outside;
  return result;
}

}  // namespace wingrock::fullorder
