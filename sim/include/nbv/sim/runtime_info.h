#pragma once

#include <string>

namespace nbv::sim {

/// Versions of the simulator's libraries and the off-screen GL it can create, for
/// `nbv doctor`. Creating the GL context is part of the query.
struct SimRuntimeInfo {
  std::string bullet_version;   ///< e.g. "3.24"
  std::string assimp_version;   ///< e.g. "5.2.5"
  bool gl_ok = false;           ///< an OSMesa context could be created and made current
  std::string gl_version;       ///< GL_VERSION of that context
  std::string gl_renderer;      ///< GL_RENDERER (llvmpipe on these machines)
  std::string gl_vendor;        ///< GL_VENDOR
  std::string gl_error;         ///< why gl_ok is false
};

/// Queries the libraries and tries to create a small OSMesa context. Never throws.
SimRuntimeInfo QuerySimRuntime();

}  // namespace nbv::sim
