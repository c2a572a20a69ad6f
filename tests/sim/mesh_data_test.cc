#include "mesh_data.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace nbv::sim::internal {
namespace {
namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

class MeshFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nbv_mesh_data_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // One textured-looking triangle; `mtllib` names its material library.
  std::string WriteObj(const std::string& mtllib) {
    const fs::path p = dir_ / "tri.obj";
    std::ofstream(p) << "# a triangle\nmtllib " << mtllib
                     << "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n";
    return p.string();
  }
  fs::path dir_;
};

// assimp read such a mesh as untextured, and training later said "no stereo feature ...
// is the model textured?".
TEST_F(MeshFile, MissingMaterialLibraryIsNamedWithItsLine) {
  const std::string obj = WriteObj("nothere.mtl");
  EXPECT_THAT([&] { LoadMeshFile(obj); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr(obj), HasSubstr("line 2"), HasSubstr("nothere.mtl"),
                        HasSubstr("material library"))));
}

TEST_F(MeshFile, PresentMaterialLibraryLoads) {
  std::ofstream(dir_ / "here.mtl") << "newmtl m\nKd 0.5 0.5 0.5\n";
  const MeshData mesh = LoadMeshFile(WriteObj("here.mtl"));
  ASSERT_EQ(mesh.parts.size(), 1u);
  EXPECT_NEAR(mesh.parts[0].diffuse_rgb.x(), 0.5, 1e-6);
}

TEST_F(MeshFile, DirectoryIsNotCalledMissing) {
  EXPECT_THAT([&] { LoadMeshFile(dir_.string()); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("not a regular file"), Not(HasSubstr("does not exist")))));
}

}  // namespace
}  // namespace nbv::sim::internal
