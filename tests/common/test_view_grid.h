#pragma once

#include "nbv/core/view_table.h"

namespace nbv::test {

/// The view-table grid the synthetic-world core tests build their databases on: 36
/// azimuths, 5 elevations over +-0.7 rad, 2 distances over 0.5-2 m.
inline ViewTableGrid TestViewGrid() {
  ViewTableGrid g;
  g.num_azimuth = 36;
  g.num_elevation = 5;
  g.min_elevation_rad = -0.7;
  g.max_elevation_rad = 0.7;
  g.num_distance = 2;
  g.min_distance_m = 0.5;
  g.max_distance_m = 2.0;
  return g;
}

}  // namespace nbv::test
