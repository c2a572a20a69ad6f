// The trained box4 database (the ctest fixture's, trained by `nbv train` on paper_box4):
// what the shared faces teach every model alike. The paper's Fig. 2 rests on it -- while
// only shared faces are in view, every model must predict the same features, or negative
// information drifts the probabilities on every frame.
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "nbv/core/model_database.h"

namespace nbv {
namespace {

std::string Database() { return std::string(NBV_BINARY_DIR) + "/databases/box4.nbvdb"; }

// A feature by its exact point: jointly learned features are written bit-identically into
// every model that has them.
using Key = std::tuple<double, double, double>;
Key KeyOf(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

TEST(Box4Database, BinsThatCannotSeeTheDistinguishingFacePredictTheSameFeaturesForEveryModel) {
  const ModelDatabase db = ModelDatabase::Load(Database());
  ASSERT_EQ(db.num_models(), 4);
  const ViewTableGrid& grid = db.model(0).view_table.grid();
  int bins_checked = 0, entries_checked = 0;
  for (int bin = 0; bin < grid.num_bins(); ++bin) {
    // The +x face (x = 0.15 m) is out of view for a camera behind its plane; bins span 10
    // degrees of azimuth, so a bin centred at x < -0.05 m (1 m away) is behind it throughout.
    if (!(grid.BinCenter(bin).x() < -0.05)) continue;
    ++bins_checked;
    std::map<Key, float> first;
    for (const ViewEntry& e : db.model(0).view_table.Entries(bin)) {
      first[KeyOf(db.model(0).points_O[e.feature])] = e.detect_probability;
    }
    for (int m = 1; m < db.num_models(); ++m) {
      std::map<Key, float> other;
      for (const ViewEntry& e : db.model(m).view_table.Entries(bin)) {
        other[KeyOf(db.model(m).points_O[e.feature])] = e.detect_probability;
      }
      for (const auto& [key, p] : other) {
        const auto it = first.find(key);
        EXPECT_TRUE(it != first.end())
            << db.model(m).name << " alone predicts a feature at (" << std::get<0>(key) << ", "
            << std::get<1>(key) << ", " << std::get<2>(key) << ") with P = " << p << " in bin "
            << bin << ", whose camera cannot see the distinguishing face";
        if (it != first.end()) {
          EXPECT_EQ(it->second, p) << "bin " << bin;
        }
        ++entries_checked;
      }
      EXPECT_EQ(other.size(), first.size()) << db.model(m).name << ", bin " << bin;
    }
  }
  EXPECT_GE(bins_checked, 12);
  EXPECT_GT(entries_checked, 1000);
}

}  // namespace
}  // namespace nbv
