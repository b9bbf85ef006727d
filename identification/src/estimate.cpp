#include "wingrock/identification/estimate.hpp"

#include <cstdio>

namespace wingrock::identification {

std::string format_estimate(const Estimate& estimate, int digits) {
  char buffer[96];
  if (std::isnan(estimate.std))
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, estimate.value);
  else
    std::snprintf(buffer, sizeof buffer, "%.*g +- %.2g", digits, estimate.value, estimate.std);
  return buffer;
}

}  // namespace wingrock::identification
