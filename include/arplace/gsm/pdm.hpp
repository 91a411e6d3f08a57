#pragma once
/// @file pdm.hpp
/// Point distribution model and regression (dissertation 3.4.2-3.4.3): from aligned boundaries
/// (each 2*L numbers) and their task parameters to the model's mean, modes and coefficients.
/// Used by the learner and by the synthetic-model generator.

#include "arplace/gsm/model.hpp"

#include <Eigen/Core>
#include <vector>

namespace arplace {

/// Mean, principal modes and eigenvalues of the boundaries (columns of H, 2L x P).
struct PointDistributionModel {
  Eigen::VectorXd mean;          ///< 2L
  Eigen::MatrixXd modes;         ///< 2L x k, unit columns
  Eigen::VectorXd eigenvalues;   ///< all, descending, >= 0
  std::vector<double> energy;    ///< cumulative fraction for k = 1..all
  Eigen::MatrixXd weights;       ///< k x P: projections of each boundary onto the kept modes
};

/// PCA of the columns of H (dissertation 3.4.2); keeps the smallest number of modes whose
/// cumulative energy reaches `energyToKeep` (in (0, 1]).
///
/// The covariance is the sample covariance (1 / (P - 1)) of the columns; its eigenvectors come from
/// Eigen's SelfAdjointEigenSolver, ordered by descending eigenvalue (negative rounding noise is
/// clamped to 0). Sign convention, so results are deterministic: the entry of largest magnitude of
/// each mode (the first one on ties) is positive. `energy[k-1]` is the fraction of the total
/// variance held by the first k modes. At least one mode is kept when the total variance is
/// positive; no mode (k = 0, energy all 1) when all boundaries are identical (total variance below
/// (1e-12 * max(1, max |H|))^2).
/// @throws PreconditionError for fewer than 2 boundaries, no rows, non-finite entries or
///         energyToKeep outside (0, 1]
PointDistributionModel fitPointDistributionModel(const Eigen::MatrixXd& boundaries, double energyToKeep);

/// Number of monomials of up to `degree` in `featureCount` variables: C(F + d, d).
/// @throws PreconditionError for negative arguments or more than 8 features
int monomialCount(int featureCount, int degree);

/// Monomials of the features up to `degree` in graded lexicographic order (1, f0, f1, f0^2, f0 f1,
/// f1^2 for two features and degree 2; 1, f0, f0^2 for one feature). `out` is resized to
/// monomialCount(featureCount, degree); no allocation when it already has that size.
/// @throws PreconditionError for negative arguments or more than 8 features
void monomials(const double* features, int featureCount, int degree, Eigen::VectorXd& out);

/// Least-squares regression (dissertation 3.4.3) from features (F x P, one column per boundary) to
/// mode weights (k x P): returns the k x M coefficients W minimising ||W * m(f_p) - b_p||^2 over
/// the columns (JacobiSVD of the P x M design matrix; minimum-norm solution when it is rank
/// deficient). `r2` receives R^2 = 1 - SS_res / SS_tot per mode, and 1 for a (numerically)
/// constant target, which the intercept fits exactly.
/// @throws PreconditionError when the column counts differ, P = 0, or an entry is not finite
Eigen::MatrixXd fitRegression(const Eigen::MatrixXd& features, const Eigen::MatrixXd& weights,
                              int degree, std::vector<double>* r2 = nullptr);

}  // namespace arplace
