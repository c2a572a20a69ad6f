// Writes the seed of the database fuzz target: a valid model database small enough for a
// fuzzer to mutate (2 models of 3 features, 4-float descriptors, a 2-bin view table, one
// feature shared across the models). Usage: nbv_fuzz_make_database_seed OUT.nbvdb
#include <cstdio>
#include <exception>

#include "nbv/core/model_database.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.nbvdb\n", argv[0]);
    return 2;
  }
  try {
    nbv::ModelDatabase db;
    db.set_model_set_fingerprint("fuzz-seed/options");
    nbv::ViewTableGrid grid;
    grid.num_azimuth = 2;
    grid.num_elevation = 1;
    grid.num_distance = 1;
    for (int m = 0; m < 2; ++m) {
      const int model = db.AddModel(m == 0 ? "a" : "b", 0.5);
      std::vector<nbv::ViewTableBuilder::Expected> seen;
      for (int f = 0; f < 3; ++f) {
        const float d[4] = {0.1f * f, 0.2f, 0.3f * m, 0.4f};
        db.AddFeature(model, Eigen::Vector3d(0.1 * f, -0.05, 0.2 + 0.1 * m),
                      cv::Mat(1, 4, CV_32F, const_cast<float*>(d)).clone(), f);
        seen.push_back({f, 0.5 + 0.1 * f, Eigen::Vector3d(0.004, 0.004, 0.01)});
      }
      nbv::ViewTableBuilder table(grid, 3);
      table.AddExpectedObservation(
          Eigen::Isometry3d(Eigen::Translation3d(1.0, 0.0, 0.3)), seen);
      db.SetViewTable(model, table.Build());
    }
    db.SetFeatureIdentities({{0, 1, 2}, {0, 3, 4}});  // feature 0 is one physical feature
    db.Validate();
    db.Save(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nbv_fuzz_make_database_seed: %s\n", e.what());
    return 1;
  }
  return 0;
}
