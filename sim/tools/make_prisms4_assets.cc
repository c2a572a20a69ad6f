// make_prisms4_assets: writes assets/models/prisms4/, four models that are not boxes
// (issue 16): right hexagonal prisms of circumradius 0.18 m and 0.34 m tall, whose side
// faces are 0.18 m wide and meet at 120 degrees. Five sides and the top are identical
// across the four; the side facing +x differs (distinguishing_normal [1, 0, 0]), the
// structure of box4 on another shape. Procedural textures (procedural_texture.h).
// Deterministic. Run it from the build tree:
//   build/sim/nbv_make_prisms4_assets assets/models/prisms4
#include <string>
#include <vector>

#include "model_set_tool_main.h"
#include "prism_model_writer.h"
#include "procedural_texture.h"

namespace {
using namespace nbv::sim::tools;

constexpr double kPxPerM = 1280;  // as box4

void WritePrisms4(const std::string& dir) {
  PrismModel shape;
  shape.sides = 6;
  shape.circumradius_m = 0.18;
  shape.height_m = 0.34;
  const cv::Size side_size = PrismSideTextureSize(shape, kPxPerM);
  const auto texture = [&](const std::string& name, cv::Size size, std::uint64_t seed,
                           TextureStyle style, const Palette& palette) {
    const std::string png = name + ".png";
    WritePng(dir + "/" + png, ProceduralTexture(seed, size, style, palette));
    return FaceMaterial{name, png};
  };
  // Sides 1-5 (azimuths 60-300 degrees) and the top, shared.
  std::vector<FaceMaterial> shared_sides;
  for (int k = 1; k < 6; ++k) {
    shared_sides.push_back(texture("shared_side" + std::to_string(k), side_size, 800 + k,
                                   kTextureStyles[k % 5], *kPalettes[k % 6]));
  }
  const FaceMaterial top = texture("shared_top", PrismTopTextureSize(shape, kPxPerM), 807,
                                   TextureStyle::kTerrazzo, kPlumPalette);
  const char* const names[] = {"hex_amber", "hex_blue", "hex_green", "hex_violet"};
  std::vector<ModelYamlEntry> entries;
  for (int i = 0; i < 4; ++i) {
    PrismModel m = shape;
    m.name = names[i];
    m.side_faces.push_back(texture("distinct_" + m.name, side_size, 811 + i,
                                   kTextureStyles[(i + 2) % 5], *kPalettes[(i + 3) % 6]));
    m.side_faces.back().material = "distinct";
    m.side_faces.insert(m.side_faces.end(), shared_sides.begin(), shared_sides.end());
    m.top = top;
    m.distinguishing_normal = std::array<int, 3>{1, 0, 0};
    WritePrismModel(dir, m, "make_prisms4_assets");
    entries.push_back(PrismYamlEntry(m));
  }
  WriteModelsYaml(dir,
                  {"Four hexagonal prisms, a shape that is not a box (written by",
                   "sim/tools/make_prisms4_assets.cc): circumradius 0.18 m, 0.34 m tall, sides",
                   "0.18 m wide. Five sides and the top are identical across the models; the",
                   "side facing +x (distinguishing_normal) differs. `size` is the bounding box.",
                   "Frame O: centre of the bottom face, z up."},
                  entries);
}

}  // namespace

int main(int argc, char** argv) {
  return RunModelSetTool(argc, argv, "make_prisms4_assets", "assets/models/prisms4",
                         WritePrisms4);
}
