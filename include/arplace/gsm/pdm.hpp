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

/// PCA of the columns of H; keeps the smallest number of modes whose cumulative energy reaches
/// `energyToKeep` (in (0, 1]). @throws PreconditionError for fewer than 2 boundaries
PointDistributionModel fitPointDistributionModel(const Eigen::MatrixXd& boundaries, double energyToKeep);

/// Monomials of the features up to `degree` in graded lexicographic order (1, f0, f1, f0^2, f0 f1,
/// f1^2 for two features and degree 2).
void monomials(const double* features, int featureCount, int degree, Eigen::VectorXd& out);

/// Least-squares regression from features (F x P) to mode weights (k x P): returns k x M
/// coefficients; `r2` receives R^2 per mode.
Eigen::MatrixXd fitRegression(const Eigen::MatrixXd& features, const Eigen::MatrixXd& weights,
                              int degree, std::vector<double>* r2 = nullptr);

}  // namespace arplace
