#pragma once

#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "nbv/core/stereo_calibration.h"

namespace nbv::sim {

/// Ground-truth images of one rendered stereo pair, all top row first, of the
/// calibration's size.
struct RenderedStereo {
  cv::Mat left;    ///< CV_8UC3 BGR, the left camera C
  cv::Mat right;   ///< CV_8UC3 BGR, the right camera (at +baseline along x_C)
  /// CV_32F: depth Z along the left camera's optical axis (m) of the surface each left
  /// pixel sees; +infinity where nothing was drawn. Empty unless requested.
  cv::Mat depth;
  /// CV_8U: the label of the instance each left pixel sees (0 = nothing). Empty unless
  /// requested.
  cv::Mat labels;
};

/// What Render() produces besides the two colour images.
struct RenderRequest {
  bool depth = true;
  bool labels = true;
};

/// Renderer options.
struct StereoRendererOptions {
  double near_m = 0.05;  ///< near clipping plane (m), > 0
  double far_m = 30.0;   ///< far clipping plane (m), > near
  Eigen::Vector3d background_rgb{0.55, 0.62, 0.70};  ///< colour where nothing is drawn, [0,1]
  Eigen::Vector3d light_direction_W{0.3, 0.2, 1.0};  ///< towards the (directional) light
  double ambient = 0.45;  ///< ambient light fraction, [0, 1]
  /// Textures are sampled trilinearly (blending two mipmap levels); false uses the nearest
  /// level: about 15 % less rasterisation work, slightly more aliasing between mip levels.
  bool trilinear_filtering = true;
  void Validate() const;  ///< throws std::invalid_argument naming the field and value
};

/// Off-screen textured, lit rendering of a stereo pair with pinhole intrinsics (OSMesa,
/// llvmpipe). Meshes are uploaded once (vertex buffers, mipmapped textures); each Render()
/// draws every visible instance twice (left and right views side by side in one
/// framebuffer) and reads back once. Not thread-safe; one GL context per renderer.
/// No GL type appears here: the implementation is private to nbv::sim.
class StereoRenderer {
 public:
  /// Throws std::invalid_argument for a bad calibration or options, std::runtime_error
  /// when no off-screen GL context can be created.
  explicit StereoRenderer(const StereoCalibration& calibration,
                          const StereoRendererOptions& options = {});
  ~StereoRenderer();
  StereoRenderer(const StereoRenderer&) = delete;
  StereoRenderer& operator=(const StereoRenderer&) = delete;

  /// Loads a mesh file with assimp (OBJ + MTL + PNG is the reference case; any format
  /// assimp reads), with its materials' diffuse colours and diffuse textures. Vertices are
  /// taken as given (metres, in the model's own frame). Returns the mesh id. Throws
  /// std::runtime_error naming the file when it cannot be read, has no triangles, or a
  /// texture it names cannot be read (naming the texture file too).
  int AddMesh(const std::string& path);
  /// An axis-aligned box centred at the origin with a uniform colour (RGB in [0,1]).
  int AddBox(const Eigen::Vector3d& size_m, const Eigen::Vector3d& rgb);
  /// A cylinder about +z, its bottom face at z = 0, with a uniform colour.
  int AddCylinder(double radius_m, double height_m, const Eigen::Vector3d& rgb);
  /// A square in the plane z = 0 with a checker pattern of `tile_m` tiles.
  int AddGroundPlane(double half_size_m, double tile_m, const Eigen::Vector3d& rgb_a,
                     const Eigen::Vector3d& rgb_b);

  /// Places mesh `mesh_id` at X_WM (mesh frame M in W) tagged `label` (1..255) in the
  /// label image. Returns the instance id.
  int AddInstance(int mesh_id, const Eigen::Isometry3d& X_WM, int label);
  void SetInstancePose(int instance_id, const Eigen::Isometry3d& X_WM);
  void SetInstanceVisible(int instance_id, bool visible);
  int num_instances() const;

  /// Renders the scene from the left camera's optical frame C at X_WC (z forward, x right,
  /// y down); the right camera is at X_WC * (baseline, 0, 0).
  RenderedStereo Render(const Eigen::Isometry3d& X_WC, const RenderRequest& request = {});

  const StereoCalibration& calibration() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nbv::sim
