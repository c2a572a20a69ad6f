#include "box_model_set_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace nbv::sim::tools {
namespace {

// Geometry of the six faces in the OBJ's order (BoxFace, then the bottom).
struct FaceFrame {
  double n[3];  // outward normal
  double u[3];  // texture u direction (to the right, seen from outside)
  double v[3];  // texture v direction (up, seen from outside)
};
constexpr FaceFrame kFaces[6] = {
    {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},    //
    {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}},   //
    {{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}},  //
    {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},   //
    {{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}},   //
    {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},   // bottom
};

// The extent along the axis of unit vector `d`.
double Extent(const std::array<double, 3>& size_m, const double d[3]) {
  return std::abs(d[0]) * size_m[0] + std::abs(d[1]) * size_m[1] + std::abs(d[2]) * size_m[2];
}

}  // namespace

std::ofstream OpenForWriting(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  return out;
}

cv::Size FaceTextureSize(const std::array<double, 3>& size_m, BoxFace face, double px_per_m) {
  const FaceFrame& f = kFaces[face];
  return cv::Size(static_cast<int>(std::lround(Extent(size_m, f.u) * px_per_m)),
                  static_cast<int>(std::lround(Extent(size_m, f.v) * px_per_m)));
}

void WritePng(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    throw std::runtime_error("cannot write " + path);
  }
  std::cout << "wrote " << path << "\n";
}

void WriteBoxModel(const std::string& dir, const BoxModel& model, const std::string& tool) {
  const std::string& name = model.name;
  const double half[3] = {model.size_m[0] / 2, model.size_m[1] / 2, model.size_m[2] / 2};
  std::ofstream obj = OpenForWriting(dir + "/" + name + ".obj");
  obj << "# " << name << ": box " << model.size_m[0] << " x " << model.size_m[1] << " x "
      << model.size_m[2] << " m, frame O at the centre of the bottom face, z up; written by "
      << tool << "\n";
  obj << "mtllib " << name << ".mtl\n";
  int vertex = 1;
  for (int face = 0; face < 6; ++face) {
    const FaceFrame& f = kFaces[face];
    // Corners: centre + n*h -/+ u*h -/+ v*h, counter-clockwise seen from outside.
    const double su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
    double c[3];
    for (int k = 0; k < 3; ++k) c[k] = f.n[k] * half[k] + half[2] * (k == 2 ? 1 : 0);
    char line[128];
    for (int i = 0; i < 4; ++i) {
      double p[3];
      for (int k = 0; k < 3; ++k) {
        p[k] = c[k] + su[i] * f.u[k] * half[k] + sv[i] * f.v[k] * half[k];
      }
      std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", p[0], p[1], p[2]);
      obj << line;
    }
    obj << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
    std::snprintf(line, sizeof(line), "vn %.1f %.1f %.1f\n", f.n[0], f.n[1], f.n[2]);
    obj << line;
    const int n = (vertex - 1) / 4 + 1;
    obj << "usemtl " << (face < kNumTexturedFaces ? model.faces[face].material : "bottom")
        << "\n";
    obj << "f";
    for (int i = 0; i < 4; ++i) obj << " " << vertex + i << "/" << vertex + i << "/" << n;
    obj << "\n";
    vertex += 4;
  }
  if (!obj) throw std::runtime_error("cannot write " + dir + "/" + name + ".obj");
  WriteMaterials(dir, name, {model.faces.begin(), model.faces.end()}, tool);
  std::cout << "wrote " << dir << "/" << name << ".obj and .mtl\n";
}

void WriteMaterials(const std::string& dir, const std::string& name,
                    const std::vector<FaceMaterial>& textured, const std::string& tool) {
  const std::string path = dir + "/" + name + ".mtl";
  std::ofstream mtl = OpenForWriting(path);
  mtl << "# materials of " << name << ".obj; written by " << tool << "\n";
  for (size_t k = 0; k < textured.size(); ++k) {
    const auto same = [&](const FaceMaterial& m) { return m.material == textured[k].material; };
    if (std::any_of(textured.begin(), textured.begin() + k, same)) continue;  // written once
    mtl << "newmtl " << textured[k].material
        << "\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\nmap_Kd " << textured[k].texture_png
        << "\n\n";
  }
  mtl << "newmtl bottom\nKa 0 0 0\nKd 0.3 0.3 0.3\nKs 0 0 0\nd 1\nillum 1\n";
  if (!mtl) throw std::runtime_error("cannot write " + path);
}

void WriteModelsYaml(const std::string& dir, const std::vector<std::string>& comment,
                     const std::vector<BoxModel>& models) {
  std::vector<ModelYamlEntry> entries;
  for (const BoxModel& m : models) entries.push_back({m.name, m.size_m, m.distinguishing_normal});
  WriteModelsYaml(dir, comment, entries);
}

void WriteModelsYaml(const std::string& dir, const std::vector<std::string>& comment,
                     const std::vector<ModelYamlEntry>& models) {
  const std::string path = dir + "/models.yaml";
  std::ofstream yaml = OpenForWriting(path);
  for (const std::string& line : comment) yaml << "# " << line << "\n";
  yaml << "models:\n";
  const double prior = 1.0 / static_cast<double>(models.size());
  for (const ModelYamlEntry& m : models) {
    yaml << "  - name: " << m.name << "\n    mesh: " << m.name << ".obj\n    size: ["
         << m.size_m[0] << ", " << m.size_m[1] << ", " << m.size_m[2] << "]\n    prior: "
         << prior << "\n";
    if (m.distinguishing_normal) {
      const auto& n = *m.distinguishing_normal;
      yaml << "    distinguishing_normal: [" << n[0] << ", " << n[1] << ", " << n[2] << "]\n";
    }
  }
  if (!yaml) throw std::runtime_error("cannot write " + path);
  std::cout << "wrote " << path << "\n";
}

}  // namespace nbv::sim::tools
