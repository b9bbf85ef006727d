#pragma once
// nanoflann kd-tree over a view of points (cell centroids): the adaptor the overset donor search and the
// solution transfer share. The points must outlive the tree.

#include <cstddef>
#include <span>

#include <nanoflann.hpp>

#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder::detail {

struct CentroidView {
  std::span<const Vec3> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using CentroidTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CentroidView>, CentroidView, 3, std::size_t>;

}  // namespace wingrock::fullorder::detail
