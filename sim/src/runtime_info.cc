#include "nbv/sim/runtime_info.h"

#include <LinearMath/btScalar.h>
#include <assimp/version.h>

#include <exception>

#include "gl_context.h"

namespace nbv::sim {

SimRuntimeInfo QuerySimRuntime() {
  SimRuntimeInfo info;
  const int bullet = btGetVersion();
  info.bullet_version = std::to_string(bullet / 100) + "." + std::to_string(bullet % 100);
  info.assimp_version = std::to_string(aiGetVersionMajor()) + "." +
                        std::to_string(aiGetVersionMinor()) + "." +
                        std::to_string(aiGetVersionPatch());
  try {
    internal::GlContext context(16, 16);
    info.gl_version = context.version();
    info.gl_renderer = context.renderer();
    info.gl_vendor = context.vendor();
    info.gl_ok = true;
  } catch (const std::exception& e) {
    info.gl_error = e.what();
  }
  return info;
}

}  // namespace nbv::sim
