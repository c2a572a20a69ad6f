// make_box4_assets: writes the paper's four box models (assets/models/box4/): textures,
// OBJ + MTL per model and models.yaml. Deterministic: the same program writes the same
// bytes. Run it from the build tree:
//   build/sim/nbv_make_box4_assets assets/models/box4
//
// Each box is 0.30 x 0.30 x 0.40 m (x, y, z) with its frame O at the centre of the bottom
// face, z up. The faces with outward normals -x, +y and -y carry three different textures
// shared by all four models (the "identical lateral faces"); the +x face is distinct per
// model (the distinguishing face, distinguishing_normal [1, 0, 0]). The textures are
// collages (collage_texture.h) at 1280 px/m.
#include <string>
#include <vector>

#include "box_model_set_writer.h"
#include "collage_texture.h"
#include "model_set_tool_main.h"

namespace {
using namespace nbv::sim::tools;

void WriteBox4(const std::string& dir) {
  const std::array<double, 3> size{0.30, 0.30, 0.40};
  // Lateral faces: 0.30 m wide x 0.40 m tall -> 384 x 512 px (1280 px/m).
  const cv::Size lateral = FaceTextureSize(size, kPlusY, 1280), top = FaceTextureSize(size, kTop, 1280);
  WritePng(dir + "/lateral_a.png", CollageTexture(101, lateral.width, lateral.height, ""));
  WritePng(dir + "/lateral_b.png", CollageTexture(202, lateral.width, lateral.height, ""));
  WritePng(dir + "/lateral_c.png", CollageTexture(303, lateral.width, lateral.height, ""));
  WritePng(dir + "/top.png", CollageTexture(404, top.width, top.height, ""));
  std::vector<BoxModel> models;
  for (int i = 1; i <= 4; ++i) {
    BoxModel m;
    m.name = "box" + std::to_string(i);
    m.size_m = size;
    const std::string png = "distinct_" + m.name + ".png";
    WritePng(dir + "/" + png, CollageTexture(1000 + 17 * i, lateral.width, lateral.height,
                                             std::to_string(i)));
    m.faces[kPlusX] = {"distinct", png};
    m.faces[kPlusY] = {"lateral_a", "lateral_a.png"};
    m.faces[kMinusX] = {"lateral_b", "lateral_b.png"};
    m.faces[kMinusY] = {"lateral_c", "lateral_c.png"};
    m.faces[kTop] = {"top", "top.png"};
    m.distinguishing_normal = std::array<int, 3>{1, 0, 0};
    WriteBoxModel(dir, m, "make_box4_assets");
    models.push_back(m);
  }
  WriteModelsYaml(dir,
                  {"The paper's four box models (written by sim/tools/make_box4_assets.cc).",
                   "Faces -x, +y, -y and the top are identical across the models; the +x face",
                   "(distinguishing_normal) differs. Frame O: centre of the bottom face, z up."},
                  models);
}

}  // namespace

int main(int argc, char** argv) {
  return RunModelSetTool(argc, argv, "make_box4_assets", "assets/models/box4", WriteBox4);
}
