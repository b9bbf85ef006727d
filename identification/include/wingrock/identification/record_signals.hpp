#pragma once
// Signals derived from a campaign record that several identification steps need: the roll rate and
// the reduced rate. A record's own `p` column is used when present; otherwise p = dphi/dt by
// second-order finite differences on the (possibly non-uniform) time grid: central inside, one-sided
// at the ends. Exact for quadratic phi(t); for a sinusoid sampled at N points per period the relative
// error is about (2 pi / N)^2 / 6.

#include <span>
#include <vector>

#include "wingrock/datasets/campaign.hpp"

namespace wingrock::identification {

// dy/dt on the grid t (strictly increasing, >= 3 points; 2 points give the constant slope).
// Throws std::invalid_argument for fewer than 2 points or mismatched sizes.
std::vector<double> differentiate(std::span<const double> t, std::span<const double> y);

// Roll rate p (rad/s) of a forced or free record: its `p` column, else dphi/dt. Throws
// std::invalid_argument naming the record for kinds without a time history.
std::vector<double> roll_rate(const datasets::Record& record);

// p_hat = p b / (2 V) with the record's span and speed.
std::vector<double> reduced_roll_rate(const datasets::Record& record);

}  // namespace wingrock::identification
