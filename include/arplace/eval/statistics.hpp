#pragma once
/// @file statistics.hpp
/// The statistics of the strategy comparisons (dissertation 4.5, Fig. 4.30): success ratios with
/// 95% Wilson score intervals, and Pearson's chi-square test of two success ratios (a 2x2
/// contingency table, 1 degree of freedom, no continuity correction) with its p-value from the
/// chi-square survival function erfc(sqrt(x / 2)). No statistics library is needed.

namespace arplace {

/// z of the two-sided 95% normal interval: Phi^-1(0.975).
inline constexpr double kZ95 = 1.959963984540054;

/// A confidence interval of a proportion, both ends in [0, 1].
struct ProportionInterval {
  double low = 0.0;
  double high = 1.0;
};

/// Wilson score interval of `successes` out of `trials` at normal quantile `z` (default: 95%):
/// (k + z^2/2 +- z sqrt(k (n - k) / n + z^2 / 4)) / (n + z^2). For trials == 0 it is [0, 1].
/// @throws PreconditionError if trials < 0, successes outside [0, trials] or z not finite and > 0
ProportionInterval wilsonInterval(long successes, long trials, double z = kZ95);

/// P(X > x) for X chi-square distributed with one degree of freedom: erfc(sqrt(x / 2)); 1 for
/// x <= 0. @throws PreconditionError for NaN
double chiSquareSurvival1(double x);

/// Pearson's chi-square test of the 2x2 table (successes, failures) x (A, B).
struct ChiSquareTest {
  /// false when a row or column of the table is empty (both strategies always or never succeed, or
  /// one has no trials): the statistic is undefined, reported as 0 with p = 1 (no evidence of a
  /// difference)
  bool defined = false;
  double statistic = 0.0;  ///< sum (observed - expected)^2 / expected [1]
  double pValue = 1.0;     ///< chiSquareSurvival1(statistic), two-sided
};

/// The chi-square test of A's success ratio against B's (the dissertation's test of ARPLACE
/// against FIXED, 4.5). @throws PreconditionError for negative counts or successes > trials
ChiSquareTest chiSquare2x2(long successesA, long trialsA, long successesB, long trialsB);

}  // namespace arplace
