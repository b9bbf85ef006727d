#include "grid_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder::detail {

namespace {
double geometric_sum(double first, double r, int n) {
  double sum = 0.0, size = first;
  for (int i = 0; i < n; ++i, size *= r) sum += size;
  return sum;
}
}  // namespace

double geometric_ratio(double length, int n, double first) {
  if (!(length > 0.0) || n < 1 || !(first > 0.0))
    throw MeshError("geometric distribution: length, cells and first spacing must be positive");
  double lo = 0.2, hi = 10.0;
  if (geometric_sum(first, lo, n) > length || geometric_sum(first, hi, n) < length)
    throw MeshError("geometric distribution: " + std::to_string(n) + " cells from a first spacing of " +
                    std::to_string(first) + " m cannot cover " + std::to_string(length) +
                    " m with a growth ratio in [0.2, 10]");
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (geometric_sum(first, mid, n) < length ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<double> geometric_cells(double length, int n, double first) {
  const double r = geometric_ratio(length, n, first);
  std::vector<double> x{0.0};
  double size = first;
  for (int i = 0; i < n; ++i, size *= r) x.push_back(x.back() + size);
  const double scale = length / x.back();  // round-off only
  for (double& v : x) v *= scale;
  x.back() = length;
  return x;
}

int geometric_cells_capped_count(double length, int n, double first, double cap) {
  if (!(cap > 0.0)) return n;
  const double limit = std::max(cap, first) * (1.0 + 1e-12);
  const int most = std::max(n, static_cast<int>(std::ceil(length / std::min(cap, first))) + 1);
  for (int m = n; m < most; ++m) {
    const std::vector<double> x = geometric_cells(length, m, first);
    if (x[x.size() - 1] - x[x.size() - 2] <= limit) return m;
  }
  return most;
}

std::vector<double> distribute(const std::vector<double>& breaks, int n,
                               const std::function<double(double)>& relative_size) {
  constexpr int kSamples = 2000;
  const std::size_t segments = breaks.size() - 1;
  std::vector<double> weight(segments, 0.0);
  double total = 0.0;
  const auto integrate = [&](double a, double b, std::vector<double>* cumulative) {
    double sum = 0.0;
    if (cumulative) cumulative->assign(1, 0.0);
    for (int q = 0; q < kSamples; ++q) {
      const double x = a + (b - a) * (q + 0.5) / kSamples;
      sum += (b - a) / kSamples / relative_size(x);
      if (cumulative) cumulative->push_back(sum);
    }
    return sum;
  };
  for (std::size_t s = 0; s < segments; ++s) total += weight[s] = integrate(breaks[s], breaks[s + 1], nullptr);
  std::vector<double> x{breaks.front()};
  std::vector<double> cumulative;
  for (std::size_t s = 0; s < segments; ++s) {
    const double a = breaks[s], b = breaks[s + 1];
    const int m = std::max(2, static_cast<int>(std::lround(n * weight[s] / total)));
    integrate(a, b, &cumulative);
    for (int c = 1; c < m; ++c) {
      const double target = weight[s] * c / m;
      const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), target);
      const std::size_t q = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - cumulative.begin()));
      const double t = (target - cumulative[q - 1]) / (cumulative[q] - cumulative[q - 1]);
      x.push_back(a + (b - a) * (static_cast<double>(q - 1) + t) / kSamples);
    }
    x.push_back(b);
  }
  return x;
}

}  // namespace wingrock::fullorder::detail
