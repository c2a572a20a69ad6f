// ViewBinLocator bins a camera position exactly as ViewTableGrid::BinOf does (the reference,
// with its two atan2), on grids of several shapes, at random positions, on and about every
// bin boundary, on the polar axis and outside the grid's elevation and distance ranges.
#include "nbv/core/view_bin_locator.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace nbv {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<ViewTableGrid> Grids() {
  std::vector<ViewTableGrid> grids;
  grids.push_back(ViewTableGrid{});  // the default: 36 x 9 x 3
  ViewTableGrid g;
  g.num_azimuth = 3;
  g.num_elevation = 1;
  grids.push_back(g);
  g.num_azimuth = 7;
  g.num_elevation = 2;
  g.min_elevation_rad = -0.3;
  g.max_elevation_rad = 1.5;
  grids.push_back(g);
  g.num_azimuth = 72;
  g.num_elevation = 17;
  g.min_elevation_rad = -1.5707;
  g.max_elevation_rad = 1.5707;
  g.num_distance = 5;
  g.min_distance_m = 0.1;
  g.max_distance_m = 10.0;
  grids.push_back(g);
  g.num_azimuth = 2;  // below 3: always the reference
  grids.push_back(g);
  return grids;
}

Eigen::Vector3d FromAngles(double azimuth, double elevation, double distance) {
  return distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                    std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
}

TEST(ViewBinLocator, RandomPositionsGetTheReferenceBin) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> distance(0.05, 12.0);
  for (const ViewTableGrid& grid : Grids()) {
    const ViewBinLocator locator(grid);
    for (int k = 0; k < 400000; ++k) {
      const Eigen::Vector3d p = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * distance(rng);
      ASSERT_EQ(locator.BinOf(p), grid.BinOf(p)) << p.transpose();
    }
  }
}

TEST(ViewBinLocator, PositionsOnAndAboutEveryBoundaryGetTheReferenceBin) {
  const std::vector<double> offsets = {0.0, 1e-15, -1e-15, 1e-12, -1e-12, 5e-10, -5e-10,
                                       1e-9, -1e-9, 2e-9, -2e-9, 1e-6, -1e-6, 3e-3, -3e-3};
  for (const ViewTableGrid& grid : Grids()) {
    const ViewBinLocator locator(grid);
    std::vector<double> azimuths, elevations;
    for (int k = 0; k <= grid.num_azimuth; ++k) azimuths.push_back(-kPi + 2.0 * kPi * k / grid.num_azimuth);
    for (int k = 0; k <= grid.num_elevation; ++k) {
      elevations.push_back(grid.min_elevation_rad +
                           k * (grid.max_elevation_rad - grid.min_elevation_rad) / grid.num_elevation);
    }
    elevations.push_back(0.0);
    for (double a : azimuths) {
      for (double e : elevations) {
        for (double da : offsets) {
          for (double de : offsets) {
            for (double d : {0.05, 1.0, grid.min_distance_m, grid.max_distance_m, 20.0}) {
              const Eigen::Vector3d p = FromAngles(a + da, e + de, d);
              ASSERT_EQ(locator.BinOf(p), grid.BinOf(p))
                  << "azimuth " << a << " + " << da << ", elevation " << e << " + " << de
                  << ", distance " << d;
            }
          }
        }
      }
    }
  }
}

TEST(ViewBinLocator, PolarAxisAndOutOfRangePositionsGetTheReferenceBin) {
  for (const ViewTableGrid& grid : Grids()) {
    const ViewBinLocator locator(grid);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -2), Eigen::Vector3d(1e-300, 0, 1),
          Eigen::Vector3d(0, -1e-12, 1), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(-1, -0.0, 0),
          Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.01, 0.02, 5.0), Eigen::Vector3d(-3, 2, -40),
          Eigen::Vector3d(1e-3, 1e-3, 0), Eigen::Vector3d(50, -50, 1)}) {
      EXPECT_EQ(locator.BinOf(p), grid.BinOf(p)) << p.transpose();
    }
  }
}

TEST(ViewBinLocator, RelativePoseUsesTheCameraCentreInTheObject) {
  const ViewTableGrid grid;
  const ViewBinLocator locator(grid);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
    X_CO.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    X_CO.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng));
    ASSERT_EQ(locator.BinOfRelativePose(X_CO), grid.BinOfRelativePose(X_CO));
  }
}

}  // namespace
}  // namespace nbv
