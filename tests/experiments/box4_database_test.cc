// The trained box4 database (the ctest fixture's, trained by `nbv train` on paper_box4):
// what the shared faces teach every model alike. The paper's Fig. 2 rests on it -- while
// only shared faces are in view, every model must predict the same features, or negative
// information drifts the probabilities on every frame.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "nbv/core/model_database.h"
#include "nbv/experiments/experiment_config.h"
#include "nbv/experiments/experiment_runner.h"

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

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(Box4Database, TheRunUsesTheDatabaseExactlyAsTrained) {
  // The fixture ran `nbv train paper_box4.yaml`; `nbv run` on the same config must load
  // that file and use it unchanged: neither rewrite the file nor post-process the loaded
  // database (the identities, unified shared faces and pooled statistics are trained).
  namespace fs = std::filesystem;
  const experiments::ExperimentConfig config = experiments::LoadExperimentConfig(
      std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml",
      {"database=" + Database()});
  const auto written = fs::last_write_time(Database());
  const std::string trained = ReadBytes(Database());
  const ModelDatabase used = experiments::PrepareDatabase(config, false);
  EXPECT_EQ(fs::last_write_time(Database()), written) << "the run rewrote the database";
  const std::string copy = (fs::path(NBV_BINARY_DIR) / "test_output" / "box4_as_used.nbvdb").string();
  fs::create_directories(fs::path(copy).parent_path());
  used.Save(copy);
  EXPECT_TRUE(ReadBytes(copy) == trained) << "the database a run uses differs from the file";
}

TEST(Box4Database, SharedFacesAreOneIdentityPerFeatureOwnedByEveryModel) {
  // box4: five faces every model shares, one distinguishing face per model. Training's
  // identities say so: most identities are owned by all four models or by one.
  const ModelDatabase db = ModelDatabase::Load(Database());
  const FeatureIdentities& ids = db.feature_identities();
  std::map<int, int> by_owner_count;
  for (const auto& owners : ids.owners) {
    std::set<int> models;
    for (const auto& [i, f] : owners) models.insert(i);
    ++by_owner_count[static_cast<int>(models.size())];
    // Owners of one identity have one point (UnifySharedFeatures ran in training).
    for (const auto& [i, f] : owners) {
      EXPECT_EQ(db.model(i).points_O[f], db.model(owners[0].first).points_O[owners[0].second]);
    }
  }
  std::ostringstream counts;
  for (const auto& [n, c] : by_owner_count) counts << n << " owners: " << c << "; ";
  RecordProperty("identities_by_owner_count", counts.str());
  EXPECT_GT(by_owner_count[4], 300) << counts.str();
  EXPECT_GT(by_owner_count[1], 4 * 50) << counts.str();
  EXPECT_LT(by_owner_count[2] + by_owner_count[3], 0.05 * ids.num_identities()) << counts.str();
}

}  // namespace
}  // namespace nbv
