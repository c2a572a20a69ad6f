#include "gl_context.h"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

namespace nbv::sim::internal {

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // RGBA, bottom row first
};

GlContext::GlContext(int width, int height)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192) {
    throw std::invalid_argument("GlContext: size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is outside 1..8192");
  }
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                         OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                         OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->context == nullptr) {
    throw std::runtime_error("GlContext: OSMesaCreateContextAttribs failed (is libosmesa6 "
                             "installed and does Mesa provide llvmpipe?)");
  }
  impl_->buffer.resize(static_cast<size_t>(width) * height * 4);
  MakeCurrent();
}

GlContext::~GlContext() {
  if (impl_ && impl_->context != nullptr) OSMesaDestroyContext(impl_->context);
}

void GlContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_,
                         height_)) {
    throw std::runtime_error("GlContext: OSMesaMakeCurrent failed for a " +
                             std::to_string(width_) + "x" + std::to_string(height_) +
                             " buffer");
  }
}

cv::Mat GlContext::ReadBgr() {
  glFinish();
  cv::Mat rgba(height_, width_, CV_8UC4, impl_->buffer.data());
  cv::Mat bgr(height_, width_, CV_8UC3);
  for (int v = 0; v < height_; ++v) {
    const unsigned char* src = rgba.ptr<unsigned char>(height_ - 1 - v);
    unsigned char* dst = bgr.ptr<unsigned char>(v);
    for (int u = 0; u < width_; ++u) {
      dst[3 * u + 0] = src[4 * u + 2];
      dst[3 * u + 1] = src[4 * u + 1];
      dst[3 * u + 2] = src[4 * u + 0];
    }
  }
  return bgr;
}

cv::Mat GlContext::ReadDepth01() {
  glFinish();
  GLint w = 0, h = 0, bytes = 0;
  void* raw = nullptr;
  if (!OSMesaGetDepthBuffer(impl_->context, &w, &h, &bytes, &raw) || raw == nullptr) {
    throw std::runtime_error("GlContext: OSMesaGetDepthBuffer failed");
  }
  cv::Mat depth(height_, width_, CV_32F);
  const double scale = 1.0 / 16777215.0;  // 24-bit depth in a 32-bit word
  for (int v = 0; v < height_; ++v) {
    const unsigned char* row =
        static_cast<const unsigned char*>(raw) + static_cast<size_t>(height_ - 1 - v) * w * bytes;
    float* dst = depth.ptr<float>(v);
    for (int u = 0; u < width_; ++u) {
      unsigned int value = 0;
      if (bytes == 4) {
        value = reinterpret_cast<const unsigned int*>(row)[u] & 0xFFFFFFu;
        dst[u] = static_cast<float>(value * scale);
      } else {  // 16-bit depth
        value = reinterpret_cast<const unsigned short*>(row)[u];
        dst[u] = static_cast<float>(value / 65535.0);
      }
    }
  }
  return depth;
}

const unsigned char* GlContext::FinishAndGetRgba() {
  glFinish();
  return impl_->buffer.data();
}

const void* GlContext::GetRawDepth(int* bytes_per_value, int* row_values) {
  GLint w = 0, h = 0, bytes = 0;
  void* raw = nullptr;
  if (!OSMesaGetDepthBuffer(impl_->context, &w, &h, &bytes, &raw) || raw == nullptr) {
    throw std::runtime_error("GlContext: OSMesaGetDepthBuffer failed");
  }
  *bytes_per_value = bytes;
  *row_values = w;
  return raw;
}

namespace {
std::string GlString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s == nullptr ? std::string("(unavailable)") : std::string(reinterpret_cast<const char*>(s));
}
}  // namespace

std::string GlContext::version() const { return GlString(GL_VERSION); }
std::string GlContext::renderer() const { return GlString(GL_RENDERER); }
std::string GlContext::vendor() const { return GlString(GL_VENDOR); }

}  // namespace nbv::sim::internal
