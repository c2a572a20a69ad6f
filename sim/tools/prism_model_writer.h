#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "box_model_set_writer.h"

namespace nbv::sim::tools {

/// A right prism on a regular polygon: `sides` side faces (3-64) of a polygon of
/// circumradius `circumradius_m`, extruded `height_m` up; frame O at the centre of the
/// bottom face, z up. Side face k has its outward normal at azimuth 2 pi k / sides (face 0
/// faces +x) and carries side_faces[k]; the top carries `top`, the bottom is plain. A shape
/// that is not a box, for the simulator's and training's mesh path (assimp reads the OBJ).
struct PrismModel {
  std::string name;
  int sides = 6;
  double circumradius_m = 0.18;
  double height_m = 0.34;
  std::vector<FaceMaterial> side_faces;  // `sides` of them
  FaceMaterial top;
  /// Written to models.yaml when set (object frame, axis-aligned: a side face's normal).
  std::optional<std::array<int, 3>> distinguishing_normal;
};

/// The texture size (px) of a side face (its width 2 r sin(pi / sides) by the height)
/// and of the top (2 r square: the top's texture is the polygon's bounding square, u along
/// +y and v along -x, as on a box's top), at `px_per_m`.
cv::Size PrismSideTextureSize(const PrismModel& model, double px_per_m);
cv::Size PrismTopTextureSize(const PrismModel& model, double px_per_m);

/// The extents of the prism's bounding box along x, y, z (m): models.yaml's `size`, which
/// the simulator gives its collision box.
std::array<double, 3> PrismBoundingSize(const PrismModel& model);

/// Writes DIR/NAME.obj and DIR/NAME.mtl; `tool` is named in their header comments.
/// Throws std::invalid_argument for a bad shape (sides outside 3-64, a non-positive size,
/// side_faces not `sides` long) and std::runtime_error naming the file when it cannot be
/// written.
void WritePrismModel(const std::string& dir, const PrismModel& model, const std::string& tool);

/// models.yaml's entry for a prism (name, mesh, bounding size, distinguishing normal), for
/// WriteModelsYaml.
ModelYamlEntry PrismYamlEntry(const PrismModel& model);

}  // namespace nbv::sim::tools
