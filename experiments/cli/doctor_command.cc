#include <iostream>

#include <Eigen/Core>
#include <opencv2/core/version.hpp>

#include "commands.h"
#include "nbv/hw/dc1394_info.h"
#include "nbv/sim/runtime_info.h"

namespace nbv::cli {
namespace {

int RunDoctor() {
  const sim::SimRuntimeInfo sim = sim::QuerySimRuntime();
  const hw::Dc1394Info dc = hw::QueryDc1394();
  std::cout << "nbv doctor\n"
            << "  Bullet     " << sim.bullet_version << "\n"
            << "  OpenCV     " << CV_VERSION << "\n"
            << "  Eigen      " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "."
            << EIGEN_MINOR_VERSION << "\n"
            << "  assimp     " << sim.assimp_version << "\n";
  if (sim.gl_ok) {
    std::cout << "  GL         " << sim.gl_version << "\n"
              << "  renderer   " << sim.gl_renderer << " (" << sim.gl_vendor << ", OSMesa)\n";
  } else {
    std::cout << "  GL         FAILED: " << sim.gl_error << "\n";
  }
  std::cout << "  libdc1394  " << dc.detail << "\n";
  if (!sim.gl_ok) {
    std::cerr << "nbv doctor: off-screen GL (OSMesa) cannot be created; the simulator "
                 "cannot render\n";
    return 1;
  }
  std::cout << "  ok: off-screen rendering available\n";
  return 0;
}

}  // namespace

void AddDoctorCommand(CLI::App& app, int& status) {
  CLI::App* sub = app.add_subcommand(
      "doctor", "Print library versions and check that off-screen GL can be created");
  sub->callback([&status] { status = RunDoctor(); });
}

}  // namespace nbv::cli
