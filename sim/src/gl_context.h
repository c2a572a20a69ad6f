#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace nbv::sim::internal {

/// The project's only off-screen GL context: an OSMesa RGBA framebuffer of a fixed size
/// with a 24-bit depth buffer. OSMesa was removed in Mesa 25.1; another headless context
/// (EGL surfaceless) would be a second implementation of this class's small surface.
class GlContext {
 public:
  /// Creates the context and makes it current. Throws std::runtime_error when OSMesa
  /// cannot create a context or bind the buffer.
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread.
  void MakeCurrent();
  int width() const { return width_; }
  int height() const { return height_; }

  /// glFinish(), then the colour buffer as BGR, top row first (OSMesa stores rows
  /// bottom-up; this flips them).
  cv::Mat ReadBgr();
  /// glFinish(), then the window-space depth buffer in [0, 1], top row first (CV_32F).
  cv::Mat ReadDepth01();

  /// glFinish(), then the raw RGBA colour buffer, width() * height() * 4 bytes, bottom row
  /// first (valid until the context is destroyed).
  const unsigned char* FinishAndGetRgba();
  /// The raw depth buffer after FinishAndGetRgba(): `bytes_per_value` is 4 (24-bit depth in
  /// the low bits) or 2; rows bottom first, `row_values` values per row.
  const void* GetRawDepth(int* bytes_per_value, int* row_values);

  /// GL_VERSION, GL_RENDERER and GL_VENDOR of the current context.
  std::string version() const;
  std::string renderer() const;
  std::string vendor() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_;
  int height_;
};

}  // namespace nbv::sim::internal
