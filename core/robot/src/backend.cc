#include "nbv/core/backend.h"

#include <stdexcept>

namespace nbv {

std::string ToString(BackendKind kind) {
  switch (kind) {
    case BackendKind::kSim: return "sim";
    case BackendKind::kHw: return "hw";
    case BackendKind::kReplay: return "replay";
  }
  return "unknown";
}

BackendKind ParseBackendKind(const std::string& text) {
  if (text == "sim") return BackendKind::kSim;
  if (text == "hw") return BackendKind::kHw;
  if (text == "replay") return BackendKind::kReplay;
  throw std::invalid_argument("backend '" + text + "' is not one of: sim, hw, replay");
}

}  // namespace nbv
