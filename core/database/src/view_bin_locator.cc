#include "nbv/core/view_bin_locator.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace nbv {

ViewBinLocator::ViewBinLocator(const ViewTableGrid& grid) : grid_(grid) {
  usable_ = grid_.num_azimuth >= 3 && grid_.max_elevation_rad > grid_.min_elevation_rad;
  if (!usable_) return;
  azimuth_scale_ = grid_.num_azimuth / (2.0 * kPi);
  elevation_scale_ = grid_.num_elevation / (grid_.max_elevation_rad - grid_.min_elevation_rad);
  azimuth_edges_.resize(grid_.num_azimuth + 1);
  for (int k = 0; k <= grid_.num_azimuth; ++k) {
    const double a = -kPi + 2.0 * kPi * k / grid_.num_azimuth;
    azimuth_edges_[k] = {std::cos(a), std::sin(a)};
  }
  elevation_edges_.resize(grid_.num_elevation + 1);
  for (int k = 0; k <= grid_.num_elevation; ++k) {
    const double e = grid_.min_elevation_rad +
                     k * (grid_.max_elevation_rad - grid_.min_elevation_rad) / grid_.num_elevation;
    elevation_edges_[k] = {std::cos(e), std::sin(e)};
  }
}

int ViewBinLocator::BinOfNearBoundary(const Eigen::Vector3d& p_OC, int a_guess,
                                      int e_guess) const {
  const double x = p_OC.x(), y = p_OC.y(), z = p_OC.z();
  const double rho = std::sqrt(x * x + y * y);
  const double dist = p_OC.norm();
  // The guess is within 0.004 rad of the angle: the bin is the guess or a neighbour, unless
  // the position is within the margin of a boundary.
  int a = -1, e = -1;
  const int n_a = grid_.num_azimuth;
  for (int k : {a_guess, a_guess - 1, a_guess + 1}) {
    k = (k + n_a) % n_a;
    if (InAzimuth(k, x, y, kMargin * rho)) {
      a = k;
      break;
    }
  }
  for (int k : {e_guess, e_guess - 1, e_guess + 1}) {
    if (k >= 0 && k < grid_.num_elevation && InElevation(k, rho, z, kMargin * dist)) {
      e = k;
      break;
    }
  }
  if (a < 0 || e < 0) return grid_.BinOf(p_OC);
  return grid_.BinFromIndices(a, e, grid_.DistanceIndex(dist));
}

int ViewBinLocator::BinOfRelativePose(const Eigen::Isometry3d& X_CO) const {
  return BinOf(-(X_CO.linear().transpose() * X_CO.translation()));
}

}  // namespace nbv
