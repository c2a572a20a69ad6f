#include "prism_model_writer.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <stdexcept>

namespace nbv::sim::tools {
namespace {

void ValidatePrism(const PrismModel& m) {
  if (m.sides < 3 || m.sides > 64) {
    throw std::invalid_argument("prism " + m.name + ": sides = " + std::to_string(m.sides) +
                                " is invalid: allowed 3-64");
  }
  if (!(m.circumradius_m > 0.0) || !(m.height_m > 0.0)) {
    throw std::invalid_argument("prism " + m.name + ": circumradius and height must be > 0 m");
  }
  if (static_cast<int>(m.side_faces.size()) != m.sides) {
    throw std::invalid_argument("prism " + m.name + ": " + std::to_string(m.side_faces.size()) +
                                " side faces for " + std::to_string(m.sides) + " sides");
  }
}

// Corner k of the polygon (between side faces k - 1 and k), at azimuth 2 pi (k - 1/2) / n.
std::array<double, 2> Corner(const PrismModel& m, int k) {
  const double a = 2.0 * std::numbers::pi * (k - 0.5) / m.sides;
  return {m.circumradius_m * std::cos(a), m.circumradius_m * std::sin(a)};
}

}  // namespace

cv::Size PrismSideTextureSize(const PrismModel& m, double px_per_m) {
  const double width = 2.0 * m.circumradius_m * std::sin(std::numbers::pi / m.sides);
  return cv::Size(static_cast<int>(std::lround(width * px_per_m)),
                  static_cast<int>(std::lround(m.height_m * px_per_m)));
}

cv::Size PrismTopTextureSize(const PrismModel& m, double px_per_m) {
  const int side = static_cast<int>(std::lround(2.0 * m.circumradius_m * px_per_m));
  return cv::Size(side, side);
}

std::array<double, 3> PrismBoundingSize(const PrismModel& m) {
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  for (int k = 0; k < m.sides; ++k) {
    const auto c = Corner(m, k);
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  // Rounded to the micrometre, as the OBJ's vertices are written (%.6f).
  const auto um = [](double v) { return std::round(v * 1e6) / 1e6; };
  return {um(hi[0] - lo[0]), um(hi[1] - lo[1]), um(m.height_m)};
}

void WritePrismModel(const std::string& dir, const PrismModel& m, const std::string& tool) {
  ValidatePrism(m);
  const int n = m.sides;
  const double h = m.height_m, r = m.circumradius_m;
  std::ofstream obj = OpenForWriting(dir + "/" + m.name + ".obj");
  obj << "# " << m.name << ": right prism on a regular " << n << "-gon of circumradius " << r
      << " m, " << h << " m tall, side face k facing azimuth 2 pi k / " << n
      << ", frame O at the centre of the bottom face, z up; written by " << tool << "\n";
  obj << "mtllib " << m.name << ".mtl\n";
  char line[160];
  // Vertices: the bottom ring (1..n), then the top ring (n+1..2n).
  for (double z : {0.0, h}) {
    for (int k = 0; k < n; ++k) {
      const auto c = Corner(m, k);
      std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", c[0], c[1], z);
      obj << line;
    }
  }
  // Texture coordinates: a side's four (1-4; u to the right seen from outside, v up), then
  // the top's polygon (5..4+n: u along +y, v along -x over the 2 r square).
  obj << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  for (int k = 0; k < n; ++k) {
    const auto c = Corner(m, k);
    std::snprintf(line, sizeof(line), "vt %.6f %.6f\n", 0.5 + c[1] / (2 * r), 0.5 - c[0] / (2 * r));
    obj << line;
  }
  // Normals: the sides' (1..n), the top's (n+1), the bottom's (n+2).
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    std::snprintf(line, sizeof(line), "vn %.6f %.6f 0\n", std::cos(a), std::sin(a));
    obj << line;
  }
  obj << "vn 0 0 1\nvn 0 0 -1\n";
  // Side k spans corners k and k + 1, counter-clockwise seen from outside.
  for (int k = 0; k < n; ++k) {
    const int b0 = 1 + k, b1 = 1 + (k + 1) % n, t0 = b0 + n, t1 = b1 + n, vn = 1 + k;
    obj << "usemtl " << m.side_faces[k].material << "\n";
    std::snprintf(line, sizeof(line), "f %d/1/%d %d/2/%d %d/3/%d %d/4/%d\n", b0, vn, b1, vn, t1,
                  vn, t0, vn);
    obj << line;
  }
  obj << "usemtl " << m.top.material << "\nf";
  for (int k = 0; k < n; ++k) obj << " " << n + 1 + k << "/" << 5 + k << "/" << n + 1;
  obj << "\nusemtl bottom\nf";
  for (int k = n - 1; k >= 0; --k) obj << " " << 1 + k << "/1/" << n + 2;
  obj << "\n";
  if (!obj) throw std::runtime_error("cannot write " + dir + "/" + m.name + ".obj");
  std::vector<FaceMaterial> textured = m.side_faces;
  textured.push_back(m.top);
  WriteMaterials(dir, m.name, textured, tool);
  std::cout << "wrote " << dir << "/" << m.name << ".obj and .mtl\n";
}

ModelYamlEntry PrismYamlEntry(const PrismModel& m) {
  return {m.name, PrismBoundingSize(m), m.distinguishing_normal};
}

}  // namespace nbv::sim::tools
