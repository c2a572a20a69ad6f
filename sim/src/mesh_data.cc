#include "mesh_data.h"

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace nbv::sim::internal {
namespace {
namespace fs = std::filesystem;

void UpdateBounds(MeshData* mesh) {
  bool first = true;
  for (const SubMesh& part : mesh->parts) {
    for (const Vertex& v : part.vertices) {
      const Eigen::Vector3d p(v.position[0], v.position[1], v.position[2]);
      if (first) {
        mesh->min_corner = mesh->max_corner = p;
        first = false;
      } else {
        mesh->min_corner = mesh->min_corner.cwiseMin(p);
        mesh->max_corner = mesh->max_corner.cwiseMax(p);
      }
    }
  }
}

Vertex MakeVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double u, double v) {
  Vertex out{};
  for (int k = 0; k < 3; ++k) {
    out.position[k] = static_cast<float>(p[k]);
    out.normal[k] = static_cast<float>(n[k]);
  }
  out.uv[0] = static_cast<float>(u);
  out.uv[1] = static_cast<float>(v);
  return out;
}

// A planar quad a, b, c, d (counter-clockwise seen from the side `n` points to).
void AddQuad(SubMesh* part, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Eigen::Vector3d& c, const Eigen::Vector3d& d, const Eigen::Vector3d& n,
             double u_scale = 1.0, double v_scale = 1.0) {
  const auto base = static_cast<unsigned int>(part->vertices.size());
  part->vertices.push_back(MakeVertex(a, n, 0, v_scale));
  part->vertices.push_back(MakeVertex(b, n, u_scale, v_scale));
  part->vertices.push_back(MakeVertex(c, n, u_scale, 0));
  part->vertices.push_back(MakeVertex(d, n, 0, 0));
  for (unsigned int i : {0u, 1u, 2u, 0u, 2u, 3u}) part->indices.push_back(base + i);
}

// assimp reads an OBJ whose material library is missing as untextured (with a log line
// no one sees); the model then has no features and training blames the texture.
void CheckObjMaterialLibraries(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".obj") return;
  std::ifstream in(path);
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    std::istringstream words(line);
    std::string keyword, library;
    if (!(words >> keyword) || keyword != "mtllib") continue;
    std::getline(words >> std::ws, library);
    while (!library.empty() && std::isspace(static_cast<unsigned char>(library.back()))) library.pop_back();
    const fs::path file = fs::path(path).parent_path() / library;
    if (!fs::is_regular_file(file)) {
      throw std::runtime_error("mesh file '" + path + "' line " + std::to_string(line_number) +
                               ": its material library '" + file.lexically_normal().string() +
                               "' (mtllib) does not exist or is not a file");
    }
  }
}

}  // namespace

MeshData LoadMeshFile(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error("mesh file '" + path + "' does not exist");
  if (!fs::is_regular_file(path)) {
    throw std::runtime_error("mesh file '" + path + "' is not a regular file (a directory?)");
  }
  CheckObjMaterialLibraries(path);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_GenNormals | aiProcess_FlipUVs |
                aiProcess_PreTransformVertices | aiProcess_JoinIdenticalVertices |
                aiProcess_ValidateDataStructure);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw std::runtime_error("mesh file '" + path + "': assimp cannot read it: " +
                             importer.GetErrorString());
  }
  MeshData mesh;
  mesh.source = path;
  const fs::path dir = fs::path(path).parent_path();
  for (unsigned int m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    if ((in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    SubMesh part;
    for (unsigned int i = 0; i < in->mNumVertices; ++i) {
      Vertex v{};
      v.position[0] = in->mVertices[i].x;
      v.position[1] = in->mVertices[i].y;
      v.position[2] = in->mVertices[i].z;
      if (in->HasNormals()) {
        v.normal[0] = in->mNormals[i].x;
        v.normal[1] = in->mNormals[i].y;
        v.normal[2] = in->mNormals[i].z;
      }
      if (in->HasTextureCoords(0)) {
        v.uv[0] = in->mTextureCoords[0][i].x;
        v.uv[1] = in->mTextureCoords[0][i].y;
      }
      part.vertices.push_back(v);
    }
    for (unsigned int f = 0; f < in->mNumFaces; ++f) {
      if (in->mFaces[f].mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) part.indices.push_back(in->mFaces[f].mIndices[k]);
    }
    if (part.indices.empty()) continue;
    if (in->mMaterialIndex < scene->mNumMaterials) {
      const aiMaterial* material = scene->mMaterials[in->mMaterialIndex];
      aiColor3D colour(1, 1, 1);
      if (material->Get(AI_MATKEY_COLOR_DIFFUSE, colour) == AI_SUCCESS) {
        part.diffuse_rgb = Eigen::Vector3d(colour.r, colour.g, colour.b);
      }
      aiString texture;
      if (material->GetTextureCount(aiTextureType_DIFFUSE) > 0 &&
          material->GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
        const fs::path name(texture.C_Str());
        const fs::path file = name.is_absolute() ? name : dir / name;
        part.texture_path = file.lexically_normal().string();
        cv::Mat image = cv::imread(part.texture_path, cv::IMREAD_COLOR);
        if (image.empty()) {
          throw std::runtime_error("mesh file '" + path + "': texture '" + part.texture_path +
                                   "' cannot be read (missing or not an image OpenCV reads)");
        }
        part.texture_bgr = image;
        // A textured surface shows the texture's own colours (OBJ's Kd multiplies them;
        // exporters often leave Kd grey). Keep Kd only for untextured parts.
        part.diffuse_rgb = Eigen::Vector3d(1, 1, 1);
      }
    }
    mesh.parts.push_back(std::move(part));
  }
  if (mesh.parts.empty()) {
    throw std::runtime_error("mesh file '" + path + "' has no triangles");
  }
  UpdateBounds(&mesh);
  return mesh;
}

MeshData MakeBoxMesh(const Eigen::Vector3d& size_m, const Eigen::Vector3d& rgb) {
  MeshData mesh;
  mesh.source = "box";
  SubMesh part;
  part.diffuse_rgb = rgb;
  const Eigen::Vector3d h = size_m / 2.0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      Eigen::Vector3d e1 = Eigen::Vector3d::Zero(), e2 = Eigen::Vector3d::Zero();
      e1[a1] = h[a1];
      e2[a2] = h[a2];
      if (sign < 0) std::swap(e1, e2);
      const Eigen::Vector3d c = n.cwiseProduct(h);
      AddQuad(&part, c - e1 - e2, c + e1 - e2, c + e1 + e2, c - e1 + e2, n);
    }
  }
  mesh.parts.push_back(std::move(part));
  UpdateBounds(&mesh);
  return mesh;
}

MeshData MakeCylinderMesh(double radius_m, double height_m, const Eigen::Vector3d& rgb,
                          int segments) {
  MeshData mesh;
  mesh.source = "cylinder";
  SubMesh part;
  part.diffuse_rgb = rgb;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * std::numbers::pi * i / segments;
    const double a1 = 2 * std::numbers::pi * (i + 1) / segments;
    const Eigen::Vector3d d0(std::cos(a0), std::sin(a0), 0), d1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3d up(0, 0, height_m);
    const Eigen::Vector3d n = (d0 + d1).normalized();
    AddQuad(&part, radius_m * d0, radius_m * d1, radius_m * d1 + up, radius_m * d0 + up, n);
    // Top and bottom fans.
    const auto base = static_cast<unsigned int>(part.vertices.size());
    part.vertices.push_back(MakeVertex(up, Eigen::Vector3d::UnitZ(), 0, 0));
    part.vertices.push_back(MakeVertex(radius_m * d0 + up, Eigen::Vector3d::UnitZ(), 0, 0));
    part.vertices.push_back(MakeVertex(radius_m * d1 + up, Eigen::Vector3d::UnitZ(), 0, 0));
    part.vertices.push_back(MakeVertex(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ(), 0, 0));
    part.vertices.push_back(MakeVertex(radius_m * d1, -Eigen::Vector3d::UnitZ(), 0, 0));
    part.vertices.push_back(MakeVertex(radius_m * d0, -Eigen::Vector3d::UnitZ(), 0, 0));
    for (unsigned int k = 0; k < 6; ++k) part.indices.push_back(base + k);
  }
  mesh.parts.push_back(std::move(part));
  UpdateBounds(&mesh);
  return mesh;
}

MeshData MakeGroundMesh(double half_size_m, double tile_m, const Eigen::Vector3d& rgb_a,
                        const Eigen::Vector3d& rgb_b) {
  MeshData mesh;
  mesh.source = "ground";
  SubMesh part;
  // A small checker texture repeated over the plane (GL_REPEAT): 2x2 tiles per period.
  const int px = 64;
  cv::Mat texture(2 * px, 2 * px, CV_8UC3);
  for (int v = 0; v < 2 * px; ++v) {
    for (int u = 0; u < 2 * px; ++u) {
      const Eigen::Vector3d& c = ((u / px + v / px) % 2 == 0) ? rgb_a : rgb_b;
      texture.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>(255 * c.z()),
                                              static_cast<uchar>(255 * c.y()),
                                              static_cast<uchar>(255 * c.x()));
    }
  }
  part.texture_bgr = texture;
  part.texture_path = "(checker)";
  const double h = half_size_m;
  const double periods = 2 * h / (2 * tile_m);
  AddQuad(&part, {-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}, Eigen::Vector3d::UnitZ(),
          periods, periods);
  mesh.parts.push_back(std::move(part));
  UpdateBounds(&mesh);
  return mesh;
}

}  // namespace nbv::sim::internal
