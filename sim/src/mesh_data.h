#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace nbv::sim::internal {

/// One vertex as the renderer uploads it: position, normal (mesh frame), texture coords
/// with v = 0 at the top row of the texture image.
struct Vertex {
  float position[3];
  float normal[3];
  float uv[2];
};

/// Triangles sharing one material.
struct SubMesh {
  std::vector<Vertex> vertices;
  std::vector<unsigned int> indices;  ///< triangles, counter-clockwise seen from outside
  Eigen::Vector3d diffuse_rgb{1, 1, 1};
  cv::Mat texture_bgr;  ///< CV_8UC3, top row first; empty = untextured
  std::string texture_path;
};

/// A mesh in its own frame M (metres).
struct MeshData {
  std::string source;  ///< file it came from, or a description
  std::vector<SubMesh> parts;
  Eigen::Vector3d min_corner = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_corner = Eigen::Vector3d::Zero();
};

/// Reads a mesh file with assimp (OBJ + MTL + textures is the reference case). Throws
/// std::runtime_error naming the file when it cannot be read or has no triangles, and
/// naming the texture file and the mesh when a texture cannot be read.
MeshData LoadMeshFile(const std::string& path);

MeshData MakeBoxMesh(const Eigen::Vector3d& size_m, const Eigen::Vector3d& rgb);
MeshData MakeCylinderMesh(double radius_m, double height_m, const Eigen::Vector3d& rgb,
                          int segments = 32);
MeshData MakeGroundMesh(double half_size_m, double tile_m, const Eigen::Vector3d& rgb_a,
                        const Eigen::Vector3d& rgb_b);

}  // namespace nbv::sim::internal
