#pragma once

#include <array>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace nbv::sim::tools {

/// The five textured faces of a box model, by outward normal, in the order the OBJ lists
/// them (the untextured bottom, -z, comes last).
enum BoxFace { kPlusX = 0, kPlusY, kMinusX, kMinusY, kTop, kNumTexturedFaces };

/// A face's material name (unique within the model) and its texture file (in the set's
/// folder; several models may name the same file: the face is shared).
struct FaceMaterial {
  std::string material;
  std::string texture_png;
};

/// One box model of a set: frame O at the centre of the bottom face, z up, extents
/// `size_m` along x, y, z.
struct BoxModel {
  std::string name;
  std::array<double, 3> size_m{};
  std::array<FaceMaterial, kNumTexturedFaces> faces;
  /// Written to models.yaml when set (object frame, axis-aligned).
  std::optional<std::array<int, 3>> distinguishing_normal;
};

/// The texture size (width x height px) that maps `face` of a box of `size_m` at
/// `px_per_m` without stretching. Texture u runs to the right and v up, seen from outside;
/// on the top, u is +y and v is -x.
cv::Size FaceTextureSize(const std::array<double, 3>& size_m, BoxFace face, double px_per_m);

/// Opens `path` for writing; throws std::runtime_error naming it when it cannot.
std::ofstream OpenForWriting(const std::string& path);

/// Writes model `name`'s NAME.mtl in `dir`: one textured material per distinct material
/// name of `textured` (in order; a name repeated is written once) and the plain `bottom`.
/// Throws std::runtime_error naming the file when it cannot be written.
void WriteMaterials(const std::string& dir, const std::string& name,
                    const std::vector<FaceMaterial>& textured, const std::string& tool);

/// Writes `image` as PNG with fixed compression settings (the bytes do not depend on
/// OpenCV's defaults); prints the path. Throws std::runtime_error naming the path.
void WritePng(const std::string& path, const cv::Mat& image);

/// Writes DIR/NAME.obj and DIR/NAME.mtl; `tool` is named in their header comments.
/// Throws std::runtime_error naming the file when it cannot be written.
void WriteBoxModel(const std::string& dir, const BoxModel& model, const std::string& tool);

/// What models.yaml says of one model (its mesh is NAME.obj in the set's folder).
struct ModelYamlEntry {
  std::string name;
  std::array<double, 3> size_m{};
  std::optional<std::array<int, 3>> distinguishing_normal;
};

/// Writes DIR/models.yaml (experiments/include/nbv/experiments/model_set_yaml.h): the
/// `comment` lines (each written as "# line"), then every model with prior 1/N.
void WriteModelsYaml(const std::string& dir, const std::vector<std::string>& comment,
                     const std::vector<ModelYamlEntry>& models);
/// The same for a set of boxes.
void WriteModelsYaml(const std::string& dir, const std::vector<std::string>& comment,
                     const std::vector<BoxModel>& models);

}  // namespace nbv::sim::tools
