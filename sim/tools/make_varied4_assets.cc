// make_varied4_assets: writes assets/models/varied4/, four box models that differ from
// box4 in everything but the structure: procedural, photographic-looking textures
// (procedural_texture.h) instead of collages, boxes of 0.36 x 0.24 x 0.30 m (x, y, z)
// instead of 0.30 x 0.30 x 0.40 m, and the distinguishing face on -y instead of +x. Faces
// +x, +y, -x and the top are identical across the four models; -y differs
// (distinguishing_normal [0, -1, 0]). All four are the same size, so that the shared faces
// are truly identical. Deterministic. Run it from the build tree:
//   build/sim/nbv_make_varied4_assets assets/models/varied4
#include <string>
#include <vector>

#include "box_model_set_writer.h"
#include "model_set_tool_main.h"
#include "procedural_texture.h"

namespace {
using namespace nbv::sim::tools;

constexpr double kPxPerM = 1280;  // as box4

void WriteVaried4(const std::string& dir) {
  const std::array<double, 3> size{0.36, 0.24, 0.30};
  const auto texture = [&](const std::string& png, BoxFace face, std::uint64_t seed,
                           TextureStyle style, const Palette& palette) {
    WritePng(dir + "/" + png,
             ProceduralTexture(seed, FaceTextureSize(size, face, kPxPerM), style, palette));
    return FaceMaterial{png.substr(0, png.size() - 4), png};
  };
  const FaceMaterial px = texture("shared_px.png", kPlusX, 501, TextureStyle::kPebbles, kStonePalette);
  const FaceMaterial py = texture("shared_py.png", kPlusY, 502, TextureStyle::kBark, kEarthPalette);
  const FaceMaterial mx = texture("shared_mx.png", kMinusX, 503, TextureStyle::kTerrazzo, kSlatePalette);
  const FaceMaterial top = texture("shared_top.png", kTop, 504, TextureStyle::kLichen, kStonePalette);
  struct Distinct {
    const char* name;
    TextureStyle style;
    Palette palette;
  };
  const Distinct distinct[] = {{"moss", TextureStyle::kLichen, kMossPalette},
                               {"rust", TextureStyle::kTerrazzo, kRustPalette},
                               {"marble", TextureStyle::kMarble, kStonePalette},
                               {"plum", TextureStyle::kPebbles, kPlumPalette}};
  std::vector<BoxModel> models;
  std::uint64_t seed = 601;
  for (const Distinct& d : distinct) {
    BoxModel m;
    m.name = d.name;
    m.size_m = size;
    m.faces[kPlusX] = px;
    m.faces[kPlusY] = py;
    m.faces[kMinusX] = mx;
    m.faces[kTop] = top;
    m.faces[kMinusY] = texture("distinct_" + m.name + ".png", kMinusY, seed++, d.style, d.palette);
    m.faces[kMinusY].material = "distinct";
    m.distinguishing_normal = std::array<int, 3>{0, -1, 0};
    WriteBoxModel(dir, m, "make_varied4_assets");
    models.push_back(m);
  }
  WriteModelsYaml(dir,
                  {"Four boxes unlike box4 (written by sim/tools/make_varied4_assets.cc):",
                   "procedural photographic-looking textures, 0.36 x 0.24 x 0.30 m. Faces +x, +y,",
                   "-x and the top are identical across the models; the -y face",
                   "(distinguishing_normal) differs. Frame O: centre of the bottom face, z up."},
                  models);
}

}  // namespace

int main(int argc, char** argv) {
  return RunModelSetTool(argc, argv, "make_varied4_assets", "assets/models/varied4",
                         WriteVaried4);
}
