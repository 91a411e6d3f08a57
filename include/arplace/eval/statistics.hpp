#pragma once
/// @file statistics.hpp
/// The statistics of the strategy comparisons (dissertation 4.5, Fig. 4.30): success ratios with
/// 95% Wilson score intervals, and Pearson's chi-square test of two success ratios (a 2x2
/// contingency table, 1 degree of freedom, no continuity correction) with its p-value from the
/// chi-square survival function erfc(sqrt(x / 2)); and Welch's two-sample t-test of mean
/// execution times (dissertation 5.6.3.3), whose p-value comes from Boost.Math's Student-t
/// distribution (boost::math::students_t, header-only, used in statistics.cpp only).

#include <span>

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

/// Mean and sample standard deviation (n - 1) of `values`; NaN for an empty span (the deviation
/// also for a single value).
struct SampleMoments {
  long n = 0;
  double mean = 0.0;
  double sd = 0.0;
};
SampleMoments sampleMoments(std::span<const double> values);

/// Welch's two-sample t-test (unequal variances) of the means of A and B:
/// t = (mean_A - mean_B) / sqrt(s_A^2 / n_A + s_B^2 / n_B), degrees of freedom by the
/// Welch-Satterthwaite equation (s_A^2/n_A + s_B^2/n_B)^2 / ((s_A^2/n_A)^2/(n_A-1) + (s_B^2/n_B)^2/(n_B-1)),
/// two-sided p = 2 P(T_df > |t|).
struct WelchTTest {
  /// false when a sample has fewer than two values or both have zero variance: t, df and p are NaN
  bool defined = false;
  double meanA = 0.0, meanB = 0.0;
  double t = 0.0;         ///< [1]; positive when A's mean is larger
  double df = 0.0;        ///< Welch-Satterthwaite degrees of freedom [1]
  double pValue = 1.0;    ///< two-sided
};

/// @throws PreconditionError for a non-finite value
WelchTTest welchTTest(std::span<const double> a, std::span<const double> b);

/// P(T > t) for T Student-t distributed with `df` > 0 degrees of freedom (Boost.Math).
/// @throws PreconditionError for NaN t or df <= 0
double studentTSurvival(double t, double df);

}  // namespace arplace
