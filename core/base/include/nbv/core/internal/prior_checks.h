#pragma once
// The checks every list of model priors gets (ModelSet, ModelDatabase, ModelBelief): each prior finite
// and >= 0, all summing to 1 within 1e-6. Internal to core.

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

namespace nbv::internal {

/// Throws std::invalid_argument "<id>: prior = <p>, must be >= 0" for a negative or
/// non-finite prior.
inline void CheckPrior(const std::string& id, double prior) {
  if (!(prior >= 0.0) || !std::isfinite(prior)) {
    std::ostringstream os;
    os << id << ": prior = " << prior << ", must be >= 0";
    throw std::invalid_argument(os.str());
  }
}

/// Throws std::invalid_argument "<where>: priors sum to <sum>, must sum to 1 (within 1e-6)".
inline void CheckPriorSum(const std::string& where, double sum) {
  if (std::abs(sum - 1.0) > 1e-6) {
    std::ostringstream os;
    os << std::setprecision(10) << where << ": priors sum to " << sum
       << ", must sum to 1 (within 1e-6)";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace nbv::internal
