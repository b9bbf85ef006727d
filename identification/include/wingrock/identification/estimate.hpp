#pragma once
// Estimate: an identified number with its standard error (one sigma), the currency of every
// identification result. std is NaN when the data give no uncertainty (e.g. zero residual degrees of
// freedom or a singular information matrix).

#include <cmath>
#include <limits>
#include <string>

namespace wingrock::identification {

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
};

// "0.01234 +- 0.00040" with `digits` significant digits of the value.
std::string format_estimate(const Estimate& estimate, int digits = 4);

}  // namespace wingrock::identification
