// make_box4_assets: writes the paper's four box models (assets/models/box4/): textures,
// OBJ + MTL per model and models.yaml. Deterministic: the same program writes the same
// bytes. Run it from the build tree:
//   build/sim/nbv_make_box4_assets assets/models/box4
//
// Each box is 0.30 x 0.30 x 0.40 m (x, y, z) with its frame O at the centre of the bottom
// face, z up. The faces with outward normals -x, +y and -y carry three different textures
// shared by all four models (the "identical lateral faces"); the +x face is distinct per
// model (the distinguishing face, distinguishing_normal [1, 0, 0]). The textures are
// high-contrast collages of shapes and glyphs at several scales (the paper used magazine
// cut-outs) so that SIFT finds many features at 320x240 from a ring of 1 m.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

constexpr double kSizeX = 0.30, kSizeY = 0.30, kSizeZ = 0.40;

// A tiny portable generator (SplitMix64): the same numbers on every platform and standard
// library, unlike std::uniform_*_distribution.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int Int(int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(Next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  double Real(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(Next() >> 11) / 9007199254740992.0;
  }

 private:
  std::uint64_t state_;
};

cv::Scalar Colour(Rng& rng) {
  // Saturated, high-contrast colours: each channel near 0 or near 255.
  const int c[3] = {rng.Int(0, 1) * 200 + rng.Int(0, 55), rng.Int(0, 1) * 200 + rng.Int(0, 55),
                    rng.Int(0, 1) * 200 + rng.Int(0, 55)};
  return cv::Scalar(c[0], c[1], c[2]);
}

// A collage of shapes at scales from ~6 to ~150 px on a W x H canvas.
cv::Mat Collage(std::uint64_t seed, int width, int height, const std::string& caption) {
  Rng rng(seed);
  cv::Mat image(height, width, CV_8UC3, Colour(rng));
  const int fonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX,
                       cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_TRIPLEX};
  // Large to small so that small detail stays on top. Seen from 1 m at 320x240 a texture
  // pixel is about 0.2 image pixels, so detail is kept at 16 texture px and above.
  const int scales[] = {160, 100, 64, 40, 24, 16};
  const int counts[] = {12, 30, 70, 160, 300, 300};
  for (int layer = 0; layer < 6; ++layer) {
    const int scale = scales[layer];
    const int count = counts[layer] * width * height / (384 * 512);
    for (int i = 0; i < count; ++i) {
      const cv::Point c(rng.Int(0, width - 1), rng.Int(0, height - 1));
      const int r = std::max(3, rng.Int(scale / 2, scale));
      const cv::Scalar colour = Colour(rng);
      switch (rng.Int(0, 4)) {
        case 0:
          cv::circle(image, c, r / 2, colour, cv::FILLED, cv::LINE_AA);
          break;
        case 1:
          cv::rectangle(image, c, c + cv::Point(rng.Int(r / 3, r), rng.Int(r / 3, r)), colour,
                        cv::FILLED, cv::LINE_AA);
          break;
        case 2: {
          std::vector<cv::Point> poly;
          const int n = rng.Int(3, 6);
          for (int k = 0; k < n; ++k) {
            poly.emplace_back(c.x + rng.Int(-r, r), c.y + rng.Int(-r, r));
          }
          cv::fillConvexPoly(image, poly, colour, cv::LINE_AA);
          break;
        }
        case 3: {
          const char letters[] = "ABCDEFGHJKLMNPQRSTUVWXYZ0123456789#&%@";
          std::string text;
          const int n = rng.Int(1, 4);
          for (int k = 0; k < n; ++k) text += letters[rng.Int(0, sizeof(letters) - 2)];
          const double font_scale = std::max(0.3, r / 30.0);
          cv::putText(image, text, c, fonts[rng.Int(0, 3)], font_scale, colour,
                      std::max(1, r / 12), cv::LINE_AA);
          break;
        }
        default:
          cv::line(image, c, c + cv::Point(rng.Int(-2 * r, 2 * r), rng.Int(-2 * r, 2 * r)),
                   colour, std::max(1, r / 8), cv::LINE_AA);
          break;
      }
    }
  }
  if (!caption.empty()) {
    // A big numeral with a contrasting outline: the distinguishing face's signature.
    const double font_scale = width / 90.0;
    const int thickness = width / 30;
    int base = 0;
    const cv::Size text = cv::getTextSize(caption, cv::FONT_HERSHEY_DUPLEX, font_scale,
                                          thickness, &base);
    const cv::Point origin((width - text.width) / 2, (height + text.height) / 2);
    cv::putText(image, caption, origin, cv::FONT_HERSHEY_DUPLEX, font_scale,
                cv::Scalar(255, 255, 255), thickness + 12, cv::LINE_AA);
    cv::putText(image, caption, origin, cv::FONT_HERSHEY_DUPLEX, font_scale,
                cv::Scalar(0, 0, 0), thickness, cv::LINE_AA);
  }
  return image;
}

void WritePng(const std::string& path, const cv::Mat& image) {
  // Fixed compression settings so that the bytes do not depend on OpenCV's defaults.
  if (!cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    throw std::runtime_error("cannot write " + path);
  }
  std::cout << "wrote " << path << "\n";
}

struct Face {
  const char* material;
  double n[3];   // outward normal
  double u[3];   // texture u direction (to the right, seen from outside)
  double v[3];   // texture v direction (up, seen from outside)
};

void WriteObj(const std::string& dir, const std::string& name, const std::string& distinct_png) {
  const Face faces[] = {
      {"distinct", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
      {"lateral_a", {0, 1, 0}, {-1, 0, 0}, {0, 0, 1}},
      {"lateral_b", {-1, 0, 0}, {0, -1, 0}, {0, 0, 1}},
      {"lateral_c", {0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {"top", {0, 0, 1}, {0, 1, 0}, {-1, 0, 0}},
      {"bottom", {0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
  };
  const double half[3] = {kSizeX / 2, kSizeY / 2, kSizeZ / 2};
  std::ofstream obj(dir + "/" + name + ".obj");
  obj << "# " << name << ": box " << kSizeX << " x " << kSizeY << " x " << kSizeZ
      << " m, frame O at the centre of the bottom face, z up; written by make_box4_assets\n";
  obj << "mtllib " << name << ".mtl\n";
  int vertex = 1;
  for (const Face& f : faces) {
    // Corners: centre + n*h -/+ u*h -/+ v*h, counter-clockwise seen from outside.
    const double su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
    double c[3];
    for (int k = 0; k < 3; ++k) c[k] = f.n[k] * half[k] + half[2] * (k == 2 ? 1 : 0);
    for (int i = 0; i < 4; ++i) {
      char line[128];
      double p[3];
      for (int k = 0; k < 3; ++k) {
        p[k] = c[k] + su[i] * f.u[k] * half[k] + sv[i] * f.v[k] * half[k];
      }
      std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", p[0], p[1], p[2]);
      obj << line;
    }
    obj << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
    char line[128];
    std::snprintf(line, sizeof(line), "vn %.1f %.1f %.1f\n", f.n[0], f.n[1], f.n[2]);
    obj << line;
    const int n = (vertex - 1) / 4 + 1;
    obj << "usemtl " << f.material << "\n";
    obj << "f";
    for (int i = 0; i < 4; ++i) obj << " " << vertex + i << "/" << vertex + i << "/" << n;
    obj << "\n";
    vertex += 4;
  }
  std::ofstream mtl(dir + "/" + name + ".mtl");
  mtl << "# materials of " << name << ".obj; written by make_box4_assets\n";
  const std::pair<const char*, std::string> maps[] = {
      {"distinct", distinct_png},        {"lateral_a", "lateral_a.png"},
      {"lateral_b", "lateral_b.png"},    {"lateral_c", "lateral_c.png"},
      {"top", "top.png"},
  };
  for (const auto& [material, png] : maps) {
    mtl << "newmtl " << material << "\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nd 1\nillum 1\nmap_Kd "
        << png << "\n\n";
  }
  mtl << "newmtl bottom\nKa 0 0 0\nKd 0.3 0.3 0.3\nKs 0 0 0\nd 1\nillum 1\n";
  std::cout << "wrote " << dir << "/" << name << ".obj and .mtl\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " OUTPUT_DIR (e.g. assets/models/box4)\n";
    return 2;
  }
  const std::string dir = argv[1];
  try {
    std::filesystem::create_directories(dir);
    // Lateral faces: 0.30 m wide x 0.40 m tall -> 384 x 512 px (1280 px/m).
    const int w = 384, h = 512;
    WritePng(dir + "/lateral_a.png", Collage(101, w, h, ""));
    WritePng(dir + "/lateral_b.png", Collage(202, w, h, ""));
    WritePng(dir + "/lateral_c.png", Collage(303, w, h, ""));
    WritePng(dir + "/top.png", Collage(404, w, w, ""));
    std::ofstream yaml(dir + "/models.yaml");
    yaml << "# The paper's four box models (written by sim/tools/make_box4_assets.cc).\n"
            "# Faces -x, +y, -y and the top are identical across the models; the +x face\n"
            "# (distinguishing_normal) differs. Frame O: centre of the bottom face, z up.\n"
            "models:\n";
    for (int i = 1; i <= 4; ++i) {
      const std::string name = "box" + std::to_string(i);
      const std::string png = "distinct_" + name + ".png";
      WritePng(dir + "/" + png, Collage(1000 + 17 * i, w, h, std::to_string(i)));
      WriteObj(dir, name, png);
      yaml << "  - name: " << name << "\n    mesh: " << name << ".obj\n    size: [" << kSizeX
           << ", " << kSizeY << ", " << kSizeZ
           << "]\n    prior: 0.25\n    distinguishing_normal: [1, 0, 0]\n";
    }
    std::cout << "wrote " << dir << "/models.yaml\n";
  } catch (const std::exception& e) {
    std::cerr << "make_box4_assets: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
