#include "wingrock/identification/record_signals.hpp"

#include <stdexcept>
#include <string>

namespace wingrock::identification {

std::vector<double> differentiate(std::span<const double> t, std::span<const double> y) {
  const std::size_t n = t.size();
  if (y.size() != n) throw std::invalid_argument("differentiate: t and y differ in length");
  if (n < 2) throw std::invalid_argument("differentiate: need at least 2 samples");
  std::vector<double> dy(n);
  if (n == 2) {
    dy[0] = dy[1] = (y[1] - y[0]) / (t[1] - t[0]);
    return dy;
  }
  // Derivative at t[k] of the parabola through (i, j, k-indices a, b, c), evaluated at x.
  auto parabola_slope = [&](std::size_t a, std::size_t b, std::size_t c, double x) {
    const double ta = t[a], tb = t[b], tc = t[c];
    return y[a] * ((x - tb) + (x - tc)) / ((ta - tb) * (ta - tc)) +
           y[b] * ((x - ta) + (x - tc)) / ((tb - ta) * (tb - tc)) +
           y[c] * ((x - ta) + (x - tb)) / ((tc - ta) * (tc - tb));
  };
  dy[0] = parabola_slope(0, 1, 2, t[0]);
  for (std::size_t i = 1; i + 1 < n; ++i) dy[i] = parabola_slope(i - 1, i, i + 1, t[i]);
  dy[n - 1] = parabola_slope(n - 3, n - 2, n - 1, t[n - 1]);
  return dy;
}

std::vector<double> roll_rate(const datasets::Record& record) {
  if (record.kind != datasets::RecordKind::forced && record.kind != datasets::RecordKind::free)
    throw std::invalid_argument("record '" + record.name + "': a roll rate needs a forced or free record, not " +
                                std::string(datasets::to_string(record.kind)));
  if (record.has_column("p")) return record.column("p");
  return differentiate(record.column("t"), record.column("phi"));
}

std::vector<double> reduced_roll_rate(const datasets::Record& record) {
  std::vector<double> p = roll_rate(record);
  const double factor = record.conditions.span / (2.0 * record.conditions.speed);
  for (double& value : p) value *= factor;
  return p;
}

}  // namespace wingrock::identification
