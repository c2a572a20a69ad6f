#pragma once

#include "nbv/core/agent_records.h"

namespace nbv::experiments {

/// The smallest eigenvalue a covariance is given before it is inverted for the NEES
/// (m^2 for positions, rad^2 for angles: a standard deviation of 1e-6 m or 1e-6 rad).
/// A particle set collapsed onto one pose reports a singular covariance; flooring it here
/// keeps the NEES finite but still huge (an error of 1 mm gives 1e6), so a collapse shows
/// in the number instead of being hidden by a larger regulariser.
inline constexpr double kCovarianceEigenvalueFloor = 1e-12;

/// Normalised estimation error squared e^T Sigma^-1 e of an error e with the covariance
/// Sigma claimed for it, both in the same coordinates: the tangent coordinates (rho m,
/// theta rad about W's axes) of the pose algebra, e = estimate (-) truth (PoseMinus), as
/// PoseFilter::Covariance reports Sigma. Sigma is symmetrised and its eigenvalues
/// are floored at kCovarianceEigenvalueFloor. Throws std::invalid_argument for a
/// non-finite error or covariance.
double Nees(const PoseVector& error, const PoseCovariance& covariance);

/// Two-sided band of the mean of `frames` independent NEES values of a consistent
/// estimator with `dof`-dimensional errors: frames * mean is chi-square with dof * frames
/// degrees of freedom, so the band is [chi2inv((1-c)/2, dof N) / N, chi2inv((1+c)/2, dof N) / N].
struct NeesBand {
  double low = 0.0;
  double high = 0.0;
};
/// Throws std::invalid_argument for frames < 1, dof < 1 or confidence outside (0, 1).
NeesBand MeanNeesBand(int frames, int dof = 6, double confidence = 0.95);

}  // namespace nbv::experiments
