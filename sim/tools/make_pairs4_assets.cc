// make_pairs4_assets: writes assets/models/pairs4/, four box models of which no single face
// names one: the +x face carries texture A or B, the +y face texture C or D, and the models
// are the four pairs (A, C), (A, D), (B, C), (B, D); faces -x, -y and the top are identical
// across all four. Each face's texture is on two models, so a model is known only once
// both +x and +y have been seen. No model has a distinguishing_normal (there is no single
// distinguishing face). Boxes of 0.32 x 0.28 x 0.34 m (x, y, z), procedural textures
// (procedural_texture.h). Deterministic. Run it from the build tree:
//   build/sim/nbv_make_pairs4_assets assets/models/pairs4
#include <string>
#include <vector>

#include "box_model_set_writer.h"
#include "model_set_tool_main.h"
#include "procedural_texture.h"

namespace {
using namespace nbv::sim::tools;

constexpr double kPxPerM = 1280;  // as box4

void WritePairs4(const std::string& dir) {
  const std::array<double, 3> size{0.32, 0.28, 0.34};
  const auto texture = [&](const std::string& material, BoxFace face, std::uint64_t seed,
                           TextureStyle style, const Palette& palette) {
    const std::string png = material + ".png";
    WritePng(dir + "/" + png,
             ProceduralTexture(seed, FaceTextureSize(size, face, kPxPerM), style, palette));
    return FaceMaterial{material, png};
  };
  const FaceMaterial x[2] = {texture("px_a", kPlusX, 701, TextureStyle::kMarble, kStonePalette),
                             texture("px_b", kPlusX, 702, TextureStyle::kPebbles, kEarthPalette)};
  const FaceMaterial y[2] = {texture("py_c", kPlusY, 703, TextureStyle::kBark, kSlatePalette),
                             texture("py_d", kPlusY, 704, TextureStyle::kLichen, kMossPalette)};
  const FaceMaterial mx = texture("shared_mx", kMinusX, 705, TextureStyle::kTerrazzo, kStonePalette);
  const FaceMaterial my = texture("shared_my", kMinusY, 706, TextureStyle::kPebbles, kSlatePalette);
  const FaceMaterial top = texture("shared_top", kTop, 707, TextureStyle::kMarble, kPlumPalette);
  std::vector<BoxModel> models;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      BoxModel m;
      m.name = std::string("pair_") + "ab"[i] + "cd"[j];
      m.size_m = size;
      m.faces[kPlusX] = x[i];
      m.faces[kPlusY] = y[j];
      m.faces[kMinusX] = mx;
      m.faces[kMinusY] = my;
      m.faces[kTop] = top;
      WriteBoxModel(dir, m, "make_pairs4_assets");
      models.push_back(m);
    }
  }
  WriteModelsYaml(dir,
                  {"Four boxes no single face names (written by sim/tools/make_pairs4_assets.cc):",
                   "+x is texture A or B, +y is C or D, the models are pair_ac, pair_ad, pair_bc,",
                   "pair_bd; -x, -y and the top are identical across the models. Both +x and +y",
                   "must be seen to tell a model, so there is no distinguishing_normal.",
                   "0.32 x 0.28 x 0.34 m. Frame O: centre of the bottom face, z up."},
                  models);
}

}  // namespace

int main(int argc, char** argv) {
  return RunModelSetTool(argc, argv, "make_pairs4_assets", "assets/models/pairs4",
                         WritePairs4);
}
