#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nbv/core/view_table.h"

namespace nbv {

/// ViewTableGrid::BinOf without its two atan2, for the loops that bin thousands of camera
/// positions (F2's pose samples, F1's particles): the same bin for every position (tested
/// against ViewTableGrid::BinOf). The azimuth and elevation are first estimated with a cheap
/// arctangent (error below 0.004 rad) and the bin they give, or a neighbour, is confirmed
/// by the signs of the position's cross products with the bin's boundary directions; a
/// position within 1e-9 rad of a boundary (where the two computations could round apart),
/// on the polar axis, not finite, or a grid with fewer than 3 azimuth bins is left to
/// ViewTableGrid::BinOf itself.
class ViewBinLocator {
 public:
  explicit ViewBinLocator(const ViewTableGrid& grid);

  /// grid().BinOf(p_OC). Inline: F2 calls it for every pose sample of every candidate.
  int BinOf(const Eigen::Vector3d& p_OC) const;
  /// grid().BinOfRelativePose(X_CO).
  int BinOfRelativePose(const Eigen::Isometry3d& X_CO) const;
  const ViewTableGrid& grid() const { return grid_; }

 private:
  // How far (rad) from a boundary a position must be for the cross-product test to decide
  // its bin: far above the rounding of either computation (~1e-15 rad), far below anything
  // a camera position means.
  static constexpr double kMargin = 1e-9;
  static constexpr double kPi = 3.14159265358979323846;

  // atan2(y, x) to within 0.004 rad (t (pi/4 + 0.273 (1 - t)) on the first octant).
  static double ApproxAtan2(double y, double x);
  // Whether (x, y) is counter-clockwise of azimuth edge a and clockwise of edge a + 1, and
  // (rho, z) above elevation edge e (or e is the lowest bin, which takes everything below)
  // and below edge e + 1 (or e is the highest), each by the margin.
  bool InAzimuth(int a, double x, double y, double margin) const;
  bool InElevation(int e, double rho, double z, double margin) const;
  // The guessed bin's neighbours, then ViewTableGrid::BinOf (out of line: rare).
  int BinOfNearBoundary(const Eigen::Vector3d& p_OC, int a_guess, int e_guess) const;

  ViewTableGrid grid_;
  bool usable_ = false;
  double azimuth_scale_ = 0.0;    // num_azimuth / (2 pi): the guess's bins per radian
  double elevation_scale_ = 0.0;  // num_elevation / (max - min)
  // (cos, sin) of the azimuth boundaries -pi + 2 pi k / num_azimuth, k = 0..num_azimuth.
  std::vector<Eigen::Vector2d> azimuth_edges_;
  // (cos, sin) of the elevation boundaries min + k (max - min) / num_elevation, k = 0..n.
  std::vector<Eigen::Vector2d> elevation_edges_;
};

inline double ViewBinLocator::ApproxAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (!(hi > 0.0)) return 0.0;
  const double t = lo / hi;
  double r = t * (0.25 * kPi + 0.273 * (1.0 - t));
  if (ay > ax) r = 0.5 * kPi - r;
  if (x < 0.0) r = kPi - r;
  return y < 0.0 ? -r : r;
}

inline bool ViewBinLocator::InAzimuth(int a, double x, double y, double margin) const {
  // The sector is narrower than pi, so the two half-planes meet only in it.
  const Eigen::Vector2d& lo = azimuth_edges_[a];
  const Eigen::Vector2d& hi = azimuth_edges_[a + 1];
  return lo.x() * y - lo.y() * x > margin && x * hi.y() - y * hi.x() > margin;
}

inline bool ViewBinLocator::InElevation(int e, double rho, double z, double margin) const {
  // In the (rho, z) half-plane, rho >= 0, the sign of the cross product with an edge at an
  // elevation in [-pi/2, pi/2] is the sign of the elevation difference.
  const int n = grid_.num_elevation;
  const Eigen::Vector2d& lo = elevation_edges_[e];
  const Eigen::Vector2d& hi = elevation_edges_[e + 1];
  return (e == 0 || lo.x() * z - lo.y() * rho > margin) &&
         (e == n - 1 || rho * hi.y() - z * hi.x() > margin);
}

inline int ViewBinLocator::BinOf(const Eigen::Vector3d& p_OC) const {
  const double x = p_OC.x(), y = p_OC.y(), z = p_OC.z();
  const double rho = std::sqrt(x * x + y * y);
  if (!usable_ || !(rho > 0.0) || !std::isfinite(rho) || !std::isfinite(z)) {
    return grid_.BinOf(p_OC);
  }
  const int a = std::clamp(static_cast<int>((ApproxAtan2(y, x) + kPi) * azimuth_scale_), 0,
                           grid_.num_azimuth - 1);
  const int e = std::clamp(
      static_cast<int>(std::floor((ApproxAtan2(z, rho) - grid_.min_elevation_rad) * elevation_scale_)),
      0, grid_.num_elevation - 1);
  const double dist = p_OC.norm();
  if (!InAzimuth(a, x, y, kMargin * rho) || !InElevation(e, rho, z, kMargin * dist)) {
    return BinOfNearBoundary(p_OC, a, e);
  }
  return grid_.BinFromIndices(a, e, grid_.DistanceIndex(dist));
}

}  // namespace nbv
