#include "nbv/experiments/nees.h"

#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "nbv/experiments/chi_square.h"

namespace nbv::experiments {

double Nees(const PoseVector& error, const PoseCovariance& covariance) {
  if (!error.allFinite()) throw std::invalid_argument("Nees: the error is not finite");
  if (!covariance.allFinite()) throw std::invalid_argument("Nees: the covariance is not finite");
  const PoseCovariance symmetric = 0.5 * (covariance + covariance.transpose());
  const Eigen::SelfAdjointEigenSolver<PoseCovariance> eigen(symmetric);
  if (eigen.info() != Eigen::Success) {
    throw std::invalid_argument("Nees: eigen-decomposition of the covariance failed");
  }
  const PoseVector projected = eigen.eigenvectors().transpose() * error;
  const PoseVector variances = eigen.eigenvalues().cwiseMax(kCovarianceEigenvalueFloor);
  return (projected.array().square() / variances.array()).sum();
}

NeesBand MeanNeesBand(int frames, int dof, double confidence) {
  if (frames < 1) {
    throw std::invalid_argument("MeanNeesBand: frames = " + std::to_string(frames) +
                                " must be >= 1");
  }
  if (dof < 1) {
    throw std::invalid_argument("MeanNeesBand: dof = " + std::to_string(dof) + " must be >= 1");
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("MeanNeesBand: confidence = " + std::to_string(confidence) +
                                " must be in (0, 1)");
  }
  const double n = frames, k = static_cast<double>(dof) * frames;
  return {ChiSquareQuantile(0.5 * (1.0 - confidence), k) / n,
          ChiSquareQuantile(0.5 * (1.0 + confidence), k) / n};
}

}  // namespace nbv::experiments
