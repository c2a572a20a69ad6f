// make_many_assets: writes a model set of many boxes whose faces are shared in a controlled
// structure (issue 16, "many objects"):
//   build/sim/nbv_make_many_assets OUTPUT_DIR K_PX K_PY K_MX K_MY K_TOP
// Face position f (+x, +y, -x, -y, top) has K_f textures of its own, and the models are
// every combination: N = K_PX * K_PY * K_MX * K_MY * K_TOP boxes, model (t_0, ..., t_4)
// carrying texture t_f on face f. So each texture of face f is on N / K_f models, a face
// with K_f = 1 is identical on all of them, and a model is named only by its faces with
// K_f > 1 seen together (none of them names it alone unless it is the only one). The
// committed sets (assets/models/many16, many64, many256) are
//   many16  4 4 1 1 1   (+x and +y name a model; 4 models share each of their textures)
//   many64  4 4 4 1 1   (+x, +y and -x; 16 models share each texture)
//   many256 4 4 4 4 1   (the four side faces; 64 models share each texture)
// Model names are "m" followed by the texture index of each face with K_f > 1 (m0312:
// +x texture 0, +y 3, -x 1, -y 2). No model has a distinguishing_normal. Boxes of
// 0.32 x 0.32 x 0.36 m (all alike, so shared faces are truly identical), procedural
// textures (procedural_texture.h), priors 1/N. Deterministic.
#include <array>
#include <charconv>
#include <iostream>
#include <string>
#include <vector>

#include "box_model_set_writer.h"
#include "model_set_tool_main.h"
#include "procedural_texture.h"

namespace {
using namespace nbv::sim::tools;

constexpr double kPxPerM = 1280;  // as box4
constexpr int kMaxTexturesPerFace = 10;  // one digit of a model name per face
constexpr int kMaxModels = 4096;
const char* const kFaceNames[kNumTexturedFaces] = {"px", "py", "mx", "my", "top"};

void WriteMany(const std::string& dir, const std::array<int, kNumTexturedFaces>& k) {
  const std::array<double, 3> size{0.32, 0.32, 0.36};
  // textures[f][t]: face f's texture t, texture n = 10 f + t of the set: its own seed, the
  // style n mod 5 and the palette (n / 5 + n) mod 6, so neighbouring textures differ in
  // both.
  std::array<std::vector<FaceMaterial>, kNumTexturedFaces> textures;
  for (int f = 0; f < kNumTexturedFaces; ++f) {
    for (int t = 0; t < k[f]; ++t) {
      const int n = f * kMaxTexturesPerFace + t;
      const std::string material = std::string(kFaceNames[f]) + "_" + std::to_string(t);
      const std::string png = material + ".png";
      WritePng(dir + "/" + png,
               ProceduralTexture(900 + static_cast<std::uint64_t>(n),
                                 FaceTextureSize(size, static_cast<BoxFace>(f), kPxPerM),
                                 kTextureStyles[n % 5], *kPalettes[(n / 5 + n) % 6]));
      textures[f].push_back({kFaceNames[f], png});
    }
  }
  int num_models = 1;
  for (int f = 0; f < kNumTexturedFaces; ++f) num_models *= k[f];
  std::vector<BoxModel> models;
  for (int index = 0; index < num_models; ++index) {
    BoxModel m;
    m.name = "m";
    m.size_m = size;
    // Mixed radix, +x the most significant digit: models are listed in name order.
    int rest = index, stride = num_models;
    for (int f = 0; f < kNumTexturedFaces; ++f) {
      stride /= k[f];
      const int t = rest / stride;
      rest %= stride;
      m.faces[f] = textures[f][t];
      if (k[f] > 1) m.name += static_cast<char>('0' + t);
    }
    WriteBoxModel(dir, m, "make_many_assets");
    models.push_back(m);
  }
  std::string counts;
  for (int f = 0; f < kNumTexturedFaces; ++f) counts += " " + std::to_string(k[f]);
  WriteModelsYaml(
      dir,
      {std::to_string(num_models) + " boxes whose faces are shared in a controlled structure",
       "(written by sim/tools/make_many_assets.cc with K_PX K_PY K_MX K_MY K_TOP =" + counts +
           "):",
       "face f has K_f textures and the models are every combination, so each texture of",
       "face f is on N / K_f models and only the faces with K_f > 1 seen together name a",
       "model (name: m + each such face's texture index, in the order +x +y -x -y top).",
       "0.32 x 0.32 x 0.36 m. Frame O: centre of the bottom face, z up."},
      models);
}

int Usage(const char* argv0, const std::string& problem) {
  if (!problem.empty()) std::cerr << "make_many_assets: " << problem << "\n";
  std::cerr << "usage: " << argv0 << " OUTPUT_DIR K_PX K_PY K_MX K_MY K_TOP\n"
            << "  K_f: textures on face f (+x, +y, -x, -y, top), each 1-" << kMaxTexturesPerFace
            << "; the set has their product (2-" << kMaxModels << ") models,\n"
            << "  e.g. " << argv0 << " assets/models/many64 4 4 4 1 1\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 + kNumTexturedFaces) return Usage(argv[0], "");
  std::array<int, kNumTexturedFaces> k{};
  long long product = 1;
  for (int f = 0; f < kNumTexturedFaces; ++f) {
    const std::string arg = argv[2 + f];
    int value = 0;
    const auto [end, error] = std::from_chars(arg.data(), arg.data() + arg.size(), value);
    if (error != std::errc() || end != arg.data() + arg.size() || value < 1 ||
        value > kMaxTexturesPerFace) {
      return Usage(argv[0], std::string("K_") + kFaceNames[f] + " = '" + arg +
                                "' is invalid: allowed an integer 1-" +
                                std::to_string(kMaxTexturesPerFace));
    }
    k[f] = value;
    product *= value;
  }
  if (product < 2 || product > kMaxModels) {
    return Usage(argv[0], "the set would have " + std::to_string(product) +
                              " models: allowed 2-" + std::to_string(kMaxModels));
  }
  return WriteModelSet("make_many_assets", argv[1],
                       [&k](const std::string& dir) { WriteMany(dir, k); });
}
