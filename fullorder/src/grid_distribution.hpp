#pragma once
// One-dimensional node distributions for the structured generators (internal).

#include <functional>
#include <vector>

namespace wingrock::fullorder::detail {

// n cells growing geometrically from `first` so that they cover [0, length] exactly: the n + 1 node
// positions 0 .. length. The ratio is solved for (it is < 1 when first * n > length). Throws MeshError when
// no ratio in [0.2, 10] fits.
std::vector<double> geometric_cells(double length, int n, double first);

// The fewest cells, at least n, of geometric_cells(length, ., first) whose last cell is at most
// max(cap, first) (cap <= 0: n). For near-body grids whose outer cells must not exceed the background's
// spacing where the grids exchange data.
int geometric_cells_capped_count(double length, int n, double first, double cap);

// About n cells over [breaks.front(), breaks.back()] with a node on every break point, sized in proportion
// to relative_size(x) (> 0): each segment gets cells in proportion to the integral of 1 / relative_size over
// it (at least 2), placed by equidistributing that integral.
std::vector<double> distribute(const std::vector<double>& breaks, int n, const std::function<double(double)>& relative_size);

// The growth ratio of a geometric distribution (for reports).
double geometric_ratio(double length, int n, double first);

}  // namespace wingrock::fullorder::detail
