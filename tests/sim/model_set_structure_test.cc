// The committed model sets have the face structure their generators advertise, read as the
// simulator reads them (experiments::LoadModelSet, then sim's mesh loading with assimp):
// which faces carry identical textures on which models.
//   box4, varied4: every face but the distinguishing one is identical on all four models;
//                  the distinguishing face differs on every pair.
//   pairs4: no face names a model (each texture is on at least two models), every two
//           models differ on some face, and no model has a distinguishing normal.
//   many16, many64, many256 (make_many_assets): face f has K_f textures, the models are
//           every combination, each texture on N / K_f models, no two models alike.
//   prisms4: hexagonal prisms (not boxes): six sides at 60-degree steps and a top, the
//           bounding box of models.yaml's size; the side facing +x differs, the rest shared.
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "mesh_data.h"
#include "nbv/experiments/model_set_yaml.h"

namespace nbv::sim {
namespace {
namespace fs = std::filesystem;

// A face's outward normal, rounded to an axis ("+x", "-y", ...), for readable messages.
using FaceKey = std::string;

std::string AxisName(const float n[3]) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(n[k]) > 0.99f) return std::string(n[k] > 0 ? "+" : "-") + "xyz"[k];
  }
  return "oblique";
}

struct LoadedModel {
  ModelSpec spec;
  internal::MeshData mesh;
  std::map<FaceKey, cv::Mat> textures;  // textured faces only
};

std::vector<LoadedModel> LoadSet(const std::string& set) {
  const ModelSet models = experiments::LoadModelSet(
      (fs::path(NBV_SOURCE_DIR) / "assets/models" / set / "models.yaml").string());
  std::vector<LoadedModel> out;
  for (const ModelSpec& spec : models.models) {
    LoadedModel m{spec, internal::LoadMeshFile(spec.mesh_path), {}};
    for (const internal::SubMesh& part : m.mesh.parts) {
      if (part.texture_bgr.empty()) continue;
      const FaceKey key = AxisName(part.vertices.front().normal);
      EXPECT_EQ(m.textures.count(key), 0u) << spec.name << ": two textured parts face " << key;
      m.textures[key] = part.texture_bgr;
    }
    out.push_back(std::move(m));
  }
  return out;
}

bool Identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

const std::vector<FaceKey> kTexturedFaces = {"+x", "+y", "-x", "-y", "+z"};

// Every model is a box of its YAML size with O at the centre of the bottom face, and has
// exactly the five textured faces (the bottom is plain).
void ExpectTexturedBoxes(const std::vector<LoadedModel>& models) {
  for (const LoadedModel& m : models) {
    const Eigen::Vector3d& s = m.spec.size_m;
    EXPECT_TRUE(m.mesh.min_corner.isApprox(Eigen::Vector3d(-s.x() / 2, -s.y() / 2, 0), 1e-5))
        << m.spec.name << " min " << m.mesh.min_corner.transpose();
    EXPECT_TRUE(m.mesh.max_corner.isApprox(Eigen::Vector3d(s.x() / 2, s.y() / 2, s.z()), 1e-5))
        << m.spec.name << " max " << m.mesh.max_corner.transpose();
    ASSERT_EQ(m.textures.size(), kTexturedFaces.size()) << m.spec.name;
    for (const FaceKey& face : kTexturedFaces) {
      ASSERT_EQ(m.textures.count(face), 1u) << m.spec.name << " has no textured " << face;
      // No stretching: the texture's aspect is the face's (u is +y on the top).
      const cv::Mat& t = m.textures.at(face);
      // Seen from outside: +-x faces are y wide, +-y faces x wide, z tall; the top is
      // y wide and x tall.
      const int axis = face[1] - 'x';
      const double width = axis == 1 ? s.x() : s.y(), height = axis == 2 ? s.x() : s.z();
      EXPECT_NEAR(t.cols / width, t.rows / height, 5) << m.spec.name << " " << face;
      EXPECT_NEAR(t.cols / width, 1280, 5) << m.spec.name << " " << face << ": px per m";
    }
  }
}

// One distinguishing face, distinct on every pair of models; every other face identical.
void ExpectOneDistinguishingFace(const std::vector<LoadedModel>& models, const FaceKey& face,
                                 const Eigen::Vector3d& normal) {
  ASSERT_EQ(models.size(), 4u);
  for (const LoadedModel& m : models) {
    ASSERT_TRUE(m.spec.distinguishing_normal_O.has_value()) << m.spec.name;
    EXPECT_EQ(*m.spec.distinguishing_normal_O, normal) << m.spec.name;
    EXPECT_EQ(m.spec.size_m, models[0].spec.size_m) << m.spec.name << ": sizes differ";
  }
  for (const FaceKey& f : kTexturedFaces) {
    for (size_t i = 0; i < models.size(); ++i) {
      for (size_t j = i + 1; j < models.size(); ++j) {
        const bool same = Identical(models[i].textures.at(f), models[j].textures.at(f));
        EXPECT_EQ(same, f != face) << models[i].spec.name << " and " << models[j].spec.name
                                   << " on " << f;
      }
    }
  }
}

TEST(ModelSetStructure, Box4SharesAllButPlusX) {
  const auto models = LoadSet("box4");
  ExpectTexturedBoxes(models);
  ExpectOneDistinguishingFace(models, "+x", Eigen::Vector3d(1, 0, 0));
}

TEST(ModelSetStructure, Varied4SharesAllButMinusYAndIsNotBox4) {
  const auto models = LoadSet("varied4");
  ExpectTexturedBoxes(models);
  ExpectOneDistinguishingFace(models, "-y", Eigen::Vector3d(0, -1, 0));
  EXPECT_TRUE(models[0].spec.size_m.isApprox(Eigen::Vector3d(0.36, 0.24, 0.30)));
  // No texture of box4 is reused.
  for (const LoadedModel& b : LoadSet("box4")) {
    for (const auto& [bf, bt] : b.textures) {
      for (const LoadedModel& v : models) {
        for (const auto& [vf, vt] : v.textures) {
          EXPECT_FALSE(Identical(bt, vt)) << b.spec.name << " " << bf << " = " << v.spec.name
                                          << " " << vf;
        }
      }
    }
  }
}

TEST(ModelSetStructure, Pairs4NamesAModelOnlyByTwoFaces) {
  const auto models = LoadSet("pairs4");
  ExpectTexturedBoxes(models);
  ASSERT_EQ(models.size(), 4u);
  for (const LoadedModel& m : models) {
    EXPECT_FALSE(m.spec.distinguishing_normal_O.has_value()) << m.spec.name;
    EXPECT_EQ(m.spec.size_m, models[0].spec.size_m) << m.spec.name << ": sizes differ";
  }
  // No face names a model: each model's texture on each face is on another model too.
  for (const LoadedModel& m : models) {
    for (const FaceKey& f : kTexturedFaces) {
      int owners = 0;
      for (const LoadedModel& other : models) {
        owners += Identical(m.textures.at(f), other.textures.at(f)) ? 1 : 0;
      }
      EXPECT_GE(owners, 2) << m.spec.name << "'s " << f << " face names it alone";
    }
  }
  // Every two models differ on some face (and, by the above, on not more than two).
  std::map<FaceKey, int> differing;  // how many pairs differ on each face
  for (size_t i = 0; i < models.size(); ++i) {
    for (size_t j = i + 1; j < models.size(); ++j) {
      int faces = 0;
      for (const FaceKey& f : kTexturedFaces) {
        if (!Identical(models[i].textures.at(f), models[j].textures.at(f))) {
          ++faces;
          ++differing[f];
        }
      }
      EXPECT_GE(faces, 1) << models[i].spec.name << " and " << models[j].spec.name
                          << " look the same from every side";
    }
  }
  // As advertised: +x and +y each split the four models two against two (4 of 6 pairs
  // differ), every other face is shared by all.
  EXPECT_EQ(differing["+x"], 4);
  EXPECT_EQ(differing["+y"], 4);
  EXPECT_EQ(differing["-x"] + differing["-y"] + differing["+z"], 0);
}

struct ManySet {
  const char* set;
  std::vector<int> textures_per_face;  // K_f in kTexturedFaces' order
};

class ManyModelSetStructure : public testing::TestWithParam<ManySet> {};

TEST_P(ManyModelSetStructure, IsEveryCombinationOfItsFacesTextures) {
  const ManySet& p = GetParam();
  const auto models = LoadSet(p.set);
  ExpectTexturedBoxes(models);
  size_t n = 1;
  for (int k : p.textures_per_face) n *= static_cast<size_t>(k);
  ASSERT_EQ(models.size(), n);
  for (const LoadedModel& m : models) {
    EXPECT_FALSE(m.spec.distinguishing_normal_O.has_value()) << m.spec.name;
    EXPECT_EQ(m.spec.size_m, models[0].spec.size_m) << m.spec.name << ": sizes differ";
    EXPECT_NEAR(m.spec.prior, 1.0 / static_cast<double>(n), 1e-12) << m.spec.name;
  }
  // Face f's distinct textures, and on how many models each is; signature[i][f]: which of
  // them model i has on face f (a texture is compared with each distinct one found so
  // far, K_f <= 4 of them, not with every model's).
  std::vector<std::vector<int>> signature(models.size());
  std::vector<cv::Mat> all_distinct;
  for (size_t f = 0; f < kTexturedFaces.size(); ++f) {
    std::vector<cv::Mat> distinct;
    std::vector<size_t> owners;
    for (size_t i = 0; i < models.size(); ++i) {
      const cv::Mat& t = models[i].textures.at(kTexturedFaces[f]);
      size_t k = 0;
      while (k < distinct.size() && !Identical(distinct[k], t)) ++k;
      if (k == distinct.size()) {
        distinct.push_back(t);
        owners.push_back(0);
      }
      ++owners[k];
      signature[i].push_back(static_cast<int>(k));
    }
    EXPECT_EQ(static_cast<int>(distinct.size()), p.textures_per_face[f]) << kTexturedFaces[f];
    for (size_t o : owners) {
      EXPECT_EQ(o, n / static_cast<size_t>(p.textures_per_face[f])) << kTexturedFaces[f];
    }
    all_distinct.insert(all_distinct.end(), distinct.begin(), distinct.end());
  }
  // The faces' textures tell every two models apart: n different signatures.
  std::map<std::vector<int>, std::string> named;
  for (size_t i = 0; i < models.size(); ++i) {
    const auto [it, inserted] = named.emplace(signature[i], models[i].spec.name);
    EXPECT_TRUE(inserted) << models[i].spec.name << " looks like " << it->second;
  }
  // No texture is on two faces.
  for (size_t a = 0; a < all_distinct.size(); ++a) {
    for (size_t b = a + 1; b < all_distinct.size(); ++b) {
      EXPECT_FALSE(Identical(all_distinct[a], all_distinct[b])) << "textures " << a << ", " << b;
    }
  }
}

TEST(ModelSetStructure, Prisms4AreHexagonalPrismsThatDifferOnlyOnTheirPlusXSide) {
  const ModelSet set = experiments::LoadModelSet(
      (fs::path(NBV_SOURCE_DIR) / "assets/models/prisms4/models.yaml").string());
  ASSERT_EQ(set.models.size(), 4u);
  // Each model's textured parts by the azimuth of their normal (degrees; 1000: the top).
  std::vector<std::map<int, cv::Mat>> parts;
  for (const ModelSpec& spec : set.models) {
    ASSERT_TRUE(spec.distinguishing_normal_O.has_value()) << spec.name;
    EXPECT_EQ(*spec.distinguishing_normal_O, Eigen::Vector3d(1, 0, 0)) << spec.name;
    const internal::MeshData mesh = internal::LoadMeshFile(spec.mesh_path);
    // The bounding box is models.yaml's size, O at the centre of the bottom face.
    const Eigen::Vector3d& s = spec.size_m;
    EXPECT_TRUE(mesh.min_corner.isApprox(Eigen::Vector3d(-s.x() / 2, -s.y() / 2, 0), 1e-5))
        << spec.name << " min " << mesh.min_corner.transpose();
    EXPECT_TRUE(mesh.max_corner.isApprox(Eigen::Vector3d(s.x() / 2, s.y() / 2, s.z()), 1e-5))
        << spec.name << " max " << mesh.max_corner.transpose();
    std::map<int, cv::Mat> by_azimuth;
    for (const internal::SubMesh& part : mesh.parts) {
      if (part.texture_bgr.empty()) continue;
      const float* n = part.vertices.front().normal;
      const int key = n[2] > 0.99f ? 1000
                                   : static_cast<int>(std::lround(
                                         std::atan2(n[1], n[0]) * 180.0 / M_PI + 360.0)) % 360;
      EXPECT_EQ(by_azimuth.count(key), 0u) << spec.name << ": two textured parts at " << key;
      by_azimuth[key] = part.texture_bgr;
    }
    EXPECT_EQ(by_azimuth.size(), 7u) << spec.name << ": six sides and a top";
    for (int a = 0; a < 360; a += 60) EXPECT_EQ(by_azimuth.count(a), 1u) << spec.name << " " << a;
    parts.push_back(std::move(by_azimuth));
  }
  for (const auto& [key, texture] : parts[0]) {
    for (size_t i = 1; i < parts.size(); ++i) {
      EXPECT_EQ(Identical(texture, parts[i].at(key)), key != 0)
          << set.models[0].name << " and " << set.models[i].name << " at " << key;
    }
  }
  EXPECT_FALSE(Identical(parts[1].at(0), parts[2].at(0)));
  EXPECT_FALSE(Identical(parts[2].at(0), parts[3].at(0)));
}

INSTANTIATE_TEST_SUITE_P(
    Sets, ManyModelSetStructure,
    testing::Values(ManySet{"many16", {4, 4, 1, 1, 1}}, ManySet{"many64", {4, 4, 4, 1, 1}},
                    ManySet{"many256", {4, 4, 4, 4, 1}}),
    [](const testing::TestParamInfo<ManySet>& p) { return std::string(p.param.set); });

}  // namespace
}  // namespace nbv::sim
