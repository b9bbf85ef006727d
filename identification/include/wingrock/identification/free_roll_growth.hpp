#pragma once
// Free-to-roll histories that have not settled yet (a CFD release runs a few cycles, not the ~50 a slow
// growth needs): the growth of the oscillation per cycle against its amplitude, from the extrema of
// phi(t), and the limit cycles where that growth passes through zero (the describing-function view of
// a weakly nonlinear oscillator: d ln a / d cycle = g(a), limit cycles at g(a*) = 0, stable where g falls
// through zero).
//
// Extrema: every sample larger or smaller than both neighbours, refined by the parabola through it and its
// neighbours (the first sample too when the history is a release at rest). A swing is the motion between
// two successive extrema, its amplitude s = |p_k+1 - p_k| / 2 (independent of the oscillation's centre).
// Successive swings give the growth per cycle g = 2 ln(s_k+1 / s_k) at the amplitude sqrt(s_k s_k+1) and
// the period t_k+2 - t_k (between the first and the last of the three extrema). For
// phi = c + A exp(sigma t) cos(omega t) sampled finely, g = 2 pi sigma / omega exactly.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "wingrock/identification/estimate.hpp"

namespace wingrock::identification {

struct RollExtremum {
  double t = 0.0;    // s
  double phi = 0.0;  // as given (rad or deg: the growth is a ratio)
};

struct GrowthPair {
  double t = 0.0;           // time of the middle extremum, s
  double amplitude = 0.0;   // sqrt(s_k s_k+1), the unit of phi
  double growth = 0.0;      // per cycle: 2 ln(s_k+1 / s_k) (> 0: growing)
  double period = 0.0;      // s
};

struct FreeRollGrowth {
  std::vector<RollExtremum> extrema;
  std::vector<GrowthPair> pairs;
};

// Throws std::invalid_argument for mismatched sizes, fewer than 3 samples, non-finite values or times that
// do not increase. `release_at_rest`: the first sample is the release (an extremum: phi0 at rest).
FreeRollGrowth free_roll_growth(std::span<const double> t, std::span<const double> phi, bool release_at_rest = true);

// A limit cycle found where the pooled growth of one condition passes through zero.
struct LimitCycleCrossing {
  Estimate amplitude;  // the zero of the fitted g(a); sigma from the fit covariance (delta method)
  Estimate period;     // the fitted period(a) at the zero, s
  bool stable = false; // g falls through zero (dg/da < 0)
};

struct LimitCycleEstimate {
  std::vector<LimitCycleCrossing> crossings;  // inside the amplitude range of the data, ascending
  double amplitude_min = 0.0, amplitude_max = 0.0;  // range of the data
  double growth_at_min = 0.0, growth_at_max = 0.0;  // the fitted g at the ends of the range
  int degree = 0;             // of the fitted polynomial g(a)
  std::size_t samples = 0;
  double residual_rms = 0.0;  // of the g fit
  // "limit_cycle" (a stable crossing), "unstable_cycle" (only unstable ones), "growing" (g > 0 over the
  // range: a cycle above amplitude_max, if any), "decaying" (g < 0 over the range).
  std::string verdict;
};

// Fits g(a) and period(a) (period: degree <= 1) by least squares polynomials of degree
// min(max_degree, clusters - 1, pairs - 1) over the pooled pairs (clusters: the occupied tenths of the
// amplitude range, so two tight groups of pairs give a line, not a curve through two points) and finds
// the zeros of g inside the data range. Throws std::invalid_argument for fewer than 2 pairs or a
// max_degree outside 1..3.
LimitCycleEstimate estimate_limit_cycle(std::span<const GrowthPair> pairs, int max_degree = 2);

}  // namespace wingrock::identification
