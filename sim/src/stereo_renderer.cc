#include "nbv/sim/stereo_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "gl_context.h"
#include "mesh_data.h"

namespace nbv::sim {
namespace {

using internal::MeshData;

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position_M;
layout(location = 1) in vec3 normal_M;
layout(location = 2) in vec2 uv;
uniform mat4 clip_from_M;
uniform mat3 R_WM;
out vec3 normal_W;
out vec2 tex_uv;
void main() {
  gl_Position = clip_from_M * vec4(position_M, 1.0);
  normal_W = R_WM * normal_M;
  tex_uv = uv;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 normal_W;
in vec2 tex_uv;
uniform sampler2D diffuse_texture;
uniform vec3 diffuse_rgb;
uniform vec3 light_W;
uniform float ambient;
uniform float label;
out vec4 colour;
void main() {
  float lambert = max(dot(normalize(normal_W), light_W), 0.0);
  vec3 albedo = diffuse_rgb * texture(diffuse_texture, tex_uv).rgb;
  colour = vec4(albedo * (ambient + (1.0 - ambient) * lambert), label);
}
)";

GLuint Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    throw std::runtime_error(std::string("StereoRenderer: shader does not compile: ") + log);
  }
  return shader;
}

struct GpuPart {
  GLuint vao = 0, vbo = 0, ibo = 0, texture = 0;
  GLsizei index_count = 0;
  Eigen::Vector3f diffuse_rgb{1, 1, 1};
};

struct GpuMesh {
  std::vector<GpuPart> parts;
};

struct Instance {
  int mesh_id = 0;
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  int label = 0;
  bool visible = true;
};

// Clip coordinates from the optical frame C (z forward, x right, y down) with OpenCV's pixel
// convention (integer pixel coordinates at pixel centres, row 0 at the top): pixel (u, v)
// lands on GL window (u + 0.5, v + 0.5). GL's window rows count from the bottom of the
// framebuffer, which OSMesa stores first in memory: drawing the image upside down in GL
// terms leaves it top row first in memory, so no flip is needed on readback.
Eigen::Matrix4d ClipFromCamera(const StereoCalibration& c, double n, double f) {
  const double W = c.size.width, H = c.size.height;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * c.fx() / W;
  P(0, 1) = 2.0 * c.K(0, 1) / W;
  P(0, 2) = 2.0 * (c.cx() + 0.5) / W - 1.0;
  P(1, 1) = 2.0 * c.fy() / H;
  P(1, 2) = 2.0 * (c.cy() + 0.5) / H - 1.0;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

}  // namespace

void StereoRendererOptions::Validate() const {
  auto bad = [](const std::string& field, double value, const std::string& allowed) {
    std::ostringstream os;
    os << "StereoRendererOptions: " << field << " = " << value << ", must be " << allowed;
    throw std::invalid_argument(os.str());
  };
  if (!(near_m > 0) || !std::isfinite(near_m)) bad("near_m", near_m, "> 0");
  if (!(far_m > near_m) || !std::isfinite(far_m)) bad("far_m", far_m, "> near_m and finite");
  for (int k = 0; k < 3; ++k) {
    if (!(background_rgb[k] >= 0 && background_rgb[k] <= 1)) {
      bad("background_rgb[" + std::to_string(k) + "]", background_rgb[k], "in [0, 1]");
    }
  }
  if (!(light_direction_W.norm() > 0) || !light_direction_W.allFinite()) {
    bad("light_direction_W.norm()", light_direction_W.norm(), "> 0");
  }
  if (!(ambient >= 0 && ambient <= 1)) bad("ambient", ambient, "in [0, 1]");
}

struct StereoRenderer::Impl {
  StereoCalibration calibration;
  StereoRendererOptions options;
  std::unique_ptr<internal::GlContext> context;
  GLuint program = 0;
  GLint loc_clip_from_M = -1, loc_R_WM = -1, loc_diffuse_rgb = -1, loc_light = -1,
        loc_ambient = -1, loc_label = -1, loc_texture = -1;
  GLuint white_texture = 0;
  std::vector<GpuMesh> meshes;
  std::vector<Instance> instances;
  Eigen::Matrix4d clip_from_C;

  ~Impl() {
    if (!context) return;
    context->MakeCurrent();
    for (GpuMesh& mesh : meshes) {
      for (GpuPart& part : mesh.parts) {
        glDeleteVertexArrays(1, &part.vao);
        glDeleteBuffers(1, &part.vbo);
        glDeleteBuffers(1, &part.ibo);
        if (part.texture != white_texture) glDeleteTextures(1, &part.texture);
      }
    }
    glDeleteTextures(1, &white_texture);
    glDeleteProgram(program);
  }

  void Init() {
    const int W = calibration.size.width, H = calibration.size.height;
    context = std::make_unique<internal::GlContext>(2 * W, H);
    const GLuint vs = Compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, kFragmentShader);
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("StereoRenderer: shader program does not link");
    glDeleteShader(vs);
    glDeleteShader(fs);
    loc_clip_from_M = glGetUniformLocation(program, "clip_from_M");
    loc_R_WM = glGetUniformLocation(program, "R_WM");
    loc_diffuse_rgb = glGetUniformLocation(program, "diffuse_rgb");
    loc_light = glGetUniformLocation(program, "light_W");
    loc_ambient = glGetUniformLocation(program, "ambient");
    loc_label = glGetUniformLocation(program, "label");
    loc_texture = glGetUniformLocation(program, "diffuse_texture");
    const unsigned char white[3] = {255, 255, 255};
    glGenTextures(1, &white_texture);
    glBindTexture(GL_TEXTURE_2D, white_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 1, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, white);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);  // instances are drawn last added first (DrawView)
    glEnable(GL_CULL_FACE);
    // The projection maps image rows (y down) to GL rows counted from the bottom of memory:
    // a reflection, so outward counter-clockwise triangles come out clockwise.
    glFrontFace(GL_CW);
    glCullFace(GL_BACK);
    clip_from_C = ClipFromCamera(calibration, options.near_m, options.far_m);
  }

  int Upload(const MeshData& data) {
    context->MakeCurrent();
    GpuMesh mesh;
    for (const internal::SubMesh& in : data.parts) {
      GpuPart part;
      glGenVertexArrays(1, &part.vao);
      glBindVertexArray(part.vao);
      glGenBuffers(1, &part.vbo);
      glBindBuffer(GL_ARRAY_BUFFER, part.vbo);
      glBufferData(GL_ARRAY_BUFFER, in.vertices.size() * sizeof(internal::Vertex),
                   in.vertices.data(), GL_STATIC_DRAW);
      glGenBuffers(1, &part.ibo);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, part.ibo);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, in.indices.size() * sizeof(unsigned int),
                   in.indices.data(), GL_STATIC_DRAW);
      const GLsizei stride = sizeof(internal::Vertex);
      glEnableVertexAttribArray(0);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                            reinterpret_cast<void*>(offsetof(internal::Vertex, position)));
      glEnableVertexAttribArray(1);
      glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                            reinterpret_cast<void*>(offsetof(internal::Vertex, normal)));
      glEnableVertexAttribArray(2);
      glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                            reinterpret_cast<void*>(offsetof(internal::Vertex, uv)));
      glBindVertexArray(0);
      part.index_count = static_cast<GLsizei>(in.indices.size());
      part.diffuse_rgb = in.diffuse_rgb.cast<float>();
      if (in.texture_bgr.empty()) {
        part.texture = white_texture;
      } else {
        cv::Mat texture = in.texture_bgr.isContinuous() ? in.texture_bgr : in.texture_bgr.clone();
        glGenTextures(1, &part.texture);
        glBindTexture(GL_TEXTURE_2D, part.texture);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        // Rows go in top row first, so texture coordinate t = 0 is the image's top row
        // (the loader flips v to match).
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, texture.cols, texture.rows, 0, GL_BGR,
                     GL_UNSIGNED_BYTE, texture.data);
        glGenerateMipmap(GL_TEXTURE_2D);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                        options.trilinear_filtering ? GL_LINEAR_MIPMAP_LINEAR
                                                    : GL_LINEAR_MIPMAP_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
      }
      mesh.parts.push_back(part);
    }
    meshes.push_back(std::move(mesh));
    return static_cast<int>(meshes.size()) - 1;
  }

  void DrawView(const Eigen::Isometry3d& X_CW, int viewport_x) {
    const int W = calibration.size.width, H = calibration.size.height;
    glViewport(viewport_x, 0, W, H);
    const Eigen::Matrix4d clip_from_W = clip_from_C * X_CW.matrix();
    // The last added first: a scene adds its background first (BuildScene: the ground, the
    // turntable, then the object), so what is in front is mostly drawn before what it hides
    // and the depth test rejects the hidden fragments before they are shaded (llvmpipe
    // tests depth early). With GL_LEQUAL (Init) a tie goes to the instance drawn last, the
    // one added first, as GL_LESS in the order added did: the same image bit for bit
    // (where the object stands on the turntable their surfaces meet at equal depth).
    for (auto it = instances.rbegin(); it != instances.rend(); ++it) {
      const Instance& instance = *it;
      if (!instance.visible) continue;
      const Eigen::Matrix4f clip_from_M = (clip_from_W * instance.X_WM.matrix()).cast<float>();
      const Eigen::Matrix3f R_WM = instance.X_WM.linear().cast<float>();
      glUniformMatrix4fv(loc_clip_from_M, 1, GL_FALSE, clip_from_M.data());
      glUniformMatrix3fv(loc_R_WM, 1, GL_FALSE, R_WM.data());
      glUniform1f(loc_label, static_cast<float>(instance.label) / 255.0f);
      for (const GpuPart& part : meshes[instance.mesh_id].parts) {
        glUniform3fv(loc_diffuse_rgb, 1, part.diffuse_rgb.data());
        glBindTexture(GL_TEXTURE_2D, part.texture);
        glBindVertexArray(part.vao);
        glDrawElements(GL_TRIANGLES, part.index_count, GL_UNSIGNED_INT, nullptr);
      }
    }
  }

  // The metric depth of each pixel from the depth buffer's window values (max_value: the
  // far plane or nothing drawn, which is +inf): z_ndc = 2 value / max - 1 and
  // z = 2 f n / ((f + n) - (f - n) z_ndc) = 2 f n / (2 f - c value), c = 2 (f - n) / max.
  // One division a pixel and no branch in the arithmetic, so the compiler vectorises it.
  template <typename T>
  void DepthFromWindow(const T* raw, unsigned int max_value, int row_values,
                       cv::Mat* depth) const {
    const double n = options.near_m, f = options.far_m;
    const double a = 2.0 * f * n, b = 2.0 * f, c = 2.0 * (f - n) / max_value;
    const float inf = std::numeric_limits<float>::infinity();
    for (int v = 0; v < depth->rows; ++v) {
      float* dst = depth->ptr<float>(v);
      const T* src = raw + static_cast<size_t>(v) * row_values;
      for (int u = 0; u < depth->cols; ++u) {
        const int value = static_cast<int>(src[u] & max_value);  // 24 bits at most
        const float z = static_cast<float>(a / (b - c * value));
        dst[u] = static_cast<unsigned int>(value) >= max_value ? inf : z;
      }
    }
  }

  RenderedStereo Render(const Eigen::Isometry3d& X_WC, const RenderRequest& request) {
    context->MakeCurrent();
    const int W = calibration.size.width, H = calibration.size.height;
    const Eigen::Vector3d& bg = options.background_rgb;
    glClearColor(static_cast<float>(bg.x()), static_cast<float>(bg.y()),
                 static_cast<float>(bg.z()), 0.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glUseProgram(program);
    const Eigen::Vector3f light = options.light_direction_W.normalized().cast<float>();
    glUniform3fv(loc_light, 1, light.data());
    glUniform1f(loc_ambient, static_cast<float>(options.ambient));
    glUniform1i(loc_texture, 0);
    glActiveTexture(GL_TEXTURE0);
    const Eigen::Isometry3d X_CW = X_WC.inverse();
    Eigen::Isometry3d X_RC = Eigen::Isometry3d::Identity();  // right camera R from left C
    X_RC.translation() = Eigen::Vector3d(-calibration.baseline_m, 0, 0);
    DrawView(X_CW, 0);
    DrawView(X_RC * X_CW, W);
    glBindVertexArray(0);

    const unsigned char* rgba = context->FinishAndGetRgba();
    RenderedStereo out;
    // The buffer is 2W wide, image top row first (see ClipFromCamera): left | right.
    const cv::Mat buffer(H, 2 * W, CV_8UC4, const_cast<unsigned char*>(rgba));
    cv::cvtColor(buffer(cv::Rect(0, 0, W, H)), out.left, cv::COLOR_RGBA2BGR);
    cv::cvtColor(buffer(cv::Rect(W, 0, W, H)), out.right, cv::COLOR_RGBA2BGR);
    if (request.labels) {
      out.labels.create(H, W, CV_8U);
      const int from_to[] = {3, 0};
      const cv::Mat left_rgba = buffer(cv::Rect(0, 0, W, H));
      cv::mixChannels(&left_rgba, 1, &out.labels, 1, from_to, 1);
    }
    if (request.depth) {
      int bytes = 0, row_values = 0;
      const void* raw = context->GetRawDepth(&bytes, &row_values);
      out.depth.create(H, W, CV_32F);
      if (bytes == 4) {
        DepthFromWindow(static_cast<const unsigned int*>(raw), 0xFFFFFFu, row_values, &out.depth);
      } else {
        DepthFromWindow(static_cast<const unsigned short*>(raw), 0xFFFFu, row_values, &out.depth);
      }
    }
    return out;
  }
};

StereoRenderer::StereoRenderer(const StereoCalibration& calibration,
                               const StereoRendererOptions& options)
    : impl_(std::make_unique<Impl>()) {
  calibration.Validate();
  options.Validate();
  impl_->calibration = calibration;
  impl_->options = options;
  impl_->Init();
}

StereoRenderer::~StereoRenderer() = default;

int StereoRenderer::AddMesh(const std::string& path) {
  return impl_->Upload(internal::LoadMeshFile(path));
}

int StereoRenderer::AddBox(const Eigen::Vector3d& size_m, const Eigen::Vector3d& rgb) {
  return impl_->Upload(internal::MakeBoxMesh(size_m, rgb));
}

int StereoRenderer::AddCylinder(double radius_m, double height_m, const Eigen::Vector3d& rgb) {
  return impl_->Upload(internal::MakeCylinderMesh(radius_m, height_m, rgb));
}

int StereoRenderer::AddGroundPlane(double half_size_m, double tile_m,
                                   const Eigen::Vector3d& rgb_a, const Eigen::Vector3d& rgb_b) {
  return impl_->Upload(internal::MakeGroundMesh(half_size_m, tile_m, rgb_a, rgb_b));
}

int StereoRenderer::AddInstance(int mesh_id, const Eigen::Isometry3d& X_WM, int label) {
  if (mesh_id < 0 || mesh_id >= static_cast<int>(impl_->meshes.size())) {
    throw std::invalid_argument("StereoRenderer::AddInstance: mesh id " +
                                std::to_string(mesh_id) + " was not added");
  }
  if (label < 0 || label > 255) {
    throw std::invalid_argument("StereoRenderer::AddInstance: label " + std::to_string(label) +
                                " is outside 0..255");
  }
  impl_->instances.push_back(Instance{mesh_id, X_WM, label, true});
  return static_cast<int>(impl_->instances.size()) - 1;
}

void StereoRenderer::SetInstancePose(int instance_id, const Eigen::Isometry3d& X_WM) {
  if (instance_id < 0 || instance_id >= num_instances()) {
    throw std::invalid_argument("StereoRenderer: no instance " + std::to_string(instance_id));
  }
  impl_->instances[instance_id].X_WM = X_WM;
}

void StereoRenderer::SetInstanceVisible(int instance_id, bool visible) {
  if (instance_id < 0 || instance_id >= num_instances()) {
    throw std::invalid_argument("StereoRenderer: no instance " + std::to_string(instance_id));
  }
  impl_->instances[instance_id].visible = visible;
}

int StereoRenderer::num_instances() const { return static_cast<int>(impl_->instances.size()); }

RenderedStereo StereoRenderer::Render(const Eigen::Isometry3d& X_WC,
                                      const RenderRequest& request) {
  if (!X_WC.matrix().allFinite()) {
    throw std::invalid_argument("StereoRenderer::Render: X_WC is not finite");
  }
  const Eigen::Matrix3d R = X_WC.linear();
  if (!(R.transpose() * R).isIdentity(1e-6) || R.determinant() < 0) {
    throw std::invalid_argument(
        "StereoRenderer::Render: X_WC's rotation is not a proper rotation (orthonormal, "
        "determinant +1)");
  }
  return impl_->Render(X_WC, request);
}

const StereoCalibration& StereoRenderer::calibration() const { return impl_->calibration; }

}  // namespace nbv::sim
