#include "nbv/experiments/stop_rule.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace nbv::experiments {

std::string ToString(RunEnd end) {
  switch (end) {
    case RunEnd::kDuration:
      return "duration";
    case RunEnd::kIdentifiedHold:
      return "identified_hold";
    case RunEnd::kInterrupted:
      return "interrupted";
    case RunEnd::kFault:
      return "fault";
  }
  return "unknown";
}

StopRule::StopRule(const StopRuleOptions& options, double identify_threshold)
    : options_(options), threshold_(identify_threshold) {
  if (!(identify_threshold > 0.0 && identify_threshold <= 1.0)) {
    std::ostringstream os;
    os << "StopRule: identify_threshold = " << identify_threshold << " must be in (0, 1]";
    throw std::invalid_argument(os.str());
  }
  if (!(options.hold_s >= 0.0) || !std::isfinite(options.hold_s)) {
    std::ostringstream os;
    os << "StopRule: stop.hold_s = " << options.hold_s << " must be finite and >= 0";
    throw std::invalid_argument(os.str());
  }
}

bool StopRule::Observe(const FrameRecord& frame) {
  if (met()) return true;
  if (options_.rule != StopRuleOptions::Rule::kIdentified) return false;
  if (since_s_.size() < frame.models.size()) since_s_.resize(frame.models.size(), std::nan(""));
  // Frames stamped every 1/rate s: allow for the rounding of their sum.
  constexpr double kStampTolerance = 1e-9;
  for (size_t i = 0; i < frame.models.size(); ++i) {
    if (!(frame.models[i].probability >= threshold_)) {
      since_s_[i] = std::nan("");
      continue;
    }
    if (std::isnan(since_s_[i])) since_s_[i] = frame.stamp_s;
    if (frame.stamp_s - since_s_[i] >= options_.hold_s - kStampTolerance && !met()) {
      held_model_ = static_cast<int>(i);
    }
  }
  return met();
}

}  // namespace nbv::experiments
