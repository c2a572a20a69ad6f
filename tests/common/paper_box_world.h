#pragma once
// The synthetic paper world the core planner and tracker tests share: the four boxes with
// 15 features a face and their database on TestViewGrid (seed 2), built once per process.

#include "nbv/core/model_database.h"
#include "nbv/core/synthetic_world.h"
#include "test_view_grid.h"

namespace nbv::test {

struct PaperBoxWorld {
  SyntheticWorld world = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 15);
  ModelDatabase db = world.BuildDatabase(TestViewGrid(), 2);
};

inline const PaperBoxWorld& SharedPaperBoxWorld() {
  static const PaperBoxWorld w;
  return w;
}

}  // namespace nbv::test
