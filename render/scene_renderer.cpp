#include "render/scene_renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "common/error.hpp"
#include "common/params/check.hpp"
#include "common/params/param_table.hpp"
#include "render/egl_context.hpp"
#include "render/internal/gl_program.hpp"
#include "render/internal/surface_texture_glsl.hpp"

namespace pccbf::render {
namespace {

// Vertices arrive in OpenGL eye coordinates with their normal, colour and texture point
// already resolved on the CPU (in double precision), so the shaders only project, texture and
// shade.
constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position_E;
layout(location = 1) in vec3 normal_E;
layout(location = 2) in vec3 color;
layout(location = 3) in vec3 texture_point;
layout(location = 4) in float texture_code;
uniform mat4 projection;
out vec3 frag_normal_E;
out vec3 frag_color;
out vec3 frag_texture_point;
flat out int frag_texture_code;
void main() {
  frag_normal_E = normal_E;
  frag_color = color;
  frag_texture_point = texture_point;
  frag_texture_code = int(texture_code + 0.5);
  gl_Position = projection * vec4(position_E, 1.0);
}
)";

constexpr const char* kFragmentShaderHead = R"(#version 330 core
in vec3 frag_normal_E;
in vec3 frag_color;
in vec3 frag_texture_point;
flat in int frag_texture_code;
uniform vec3 to_light_E;
uniform float ambient;
out vec4 out_color;
)";

constexpr const char* kFragmentShaderMain = R"(
void main() {
  vec3 n = normalize(frag_normal_E);
  if (!gl_FrontFacing) n = -n;
  float lambert = max(dot(n, to_light_E), 0.0);
  vec3 albedo = frag_color * TextureFactor(frag_texture_code, frag_texture_point);
  out_color = vec4(albedo * (ambient + (1.0 - ambient) * lambert), 1.0);
}
)";

void CheckIntrinsics(const CameraIntrinsics& k) {
  PCCBF_THROW_UNLESS(k.width_px >= 1 && k.height_px >= 1 && k.fx_px > 0.0 && k.fy_px > 0.0,
                     kConfig,
                     "renderer: camera intrinsics need width_px, height_px >= 1 and fx_px, "
                     "fy_px > 0, got " +
                         std::to_string(k.width_px) + "x" + std::to_string(k.height_px) +
                         " px, fx " + std::to_string(k.fx_px) + ", fy " +
                         std::to_string(k.fy_px));
}

// One interleaved vertex: eye position, eye normal, colour in [0, 1], the texture's pattern
// point p_M / scale_m + o(seed) and its pattern code.
struct Vertex {
  float position[3];
  float normal[3];
  float color[3];
  float texture_point[3];
  float texture_code;
};

}  // namespace

void SceneRendererConfig::Validate(const char* section) const {
  // The ranges come from Serialize, checked over a table of a copy under `section`.
  SceneRendererConfig copy = *this;
  params::ParamTable table;
  params::TableBuilder(&table).Section(section, &copy);
  table.CheckRanges();
  params::CheckOrder(params::Key(section, "near_m"), near_m, params::Order::kLess,
                     params::Key(section, "far_m"), far_m, "the clip planes must leave a range");
  params::CheckRule(to_light_W.allFinite() && to_light_W.norm() > 0.0,
                    params::Key(section, "to_light_W"), "(vector)",
                    "must be a finite, non-zero direction");
}

Eigen::Matrix4d PinholeProjectionMatrix(const CameraIntrinsics& k, double near_m, double far_m) {
  // Window x = u + 0.5 and window y = H - (v + 0.5) (see the header); with NDC = 2 * window /
  // size - 1 and w_clip = -z_E = z_C this gives the first two rows below.
  const double w = k.width_px;
  const double h = k.height_px;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * k.fx_px / w;
  p(0, 2) = 1.0 - 2.0 * (k.cx_px + 0.5) / w;
  p(1, 1) = 2.0 * k.fy_px / h;
  p(1, 2) = 2.0 * (k.cy_px + 0.5) / h - 1.0;
  p(2, 2) = -(far_m + near_m) / (far_m - near_m);
  p(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  p(3, 2) = -1.0;
  return p;
}

struct SceneRenderer::Impl {
  EglContext* context = nullptr;
  SceneRendererConfig config;
  GLuint program = 0;
  GLuint vertex_array = 0;
  GLuint vertex_buffer = 0;
  GLuint index_buffer = 0;
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  std::vector<float> depth_rows;
  std::vector<std::uint8_t> color_rows;

  ~Impl() {
    if (context == nullptr || program == 0) return;
    context->MakeCurrent();
    glDeleteBuffers(1, &vertex_buffer);
    glDeleteBuffers(1, &index_buffer);
    glDeleteVertexArrays(1, &vertex_array);
    glDeleteProgram(program);
  }

  // Fills `vertices` and `indices` with every mesh in eye coordinates.
  void Gather(const Eigen::Isometry3d& X_WC, const std::vector<MeshInstance>& meshes) {
    vertices.clear();
    indices.clear();
    const Eigen::Matrix3d optical_to_eye = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    const Eigen::Isometry3d X_CW = X_WC.inverse();
    for (const MeshInstance& instance : meshes) {
      PCCBF_DEMAND(instance.mesh != nullptr);
      const Mesh& mesh = *instance.mesh;
      PCCBF_DEMAND(mesh.normals.size() == mesh.positions_m.size());
      const Eigen::Isometry3d X_CM = X_CW * instance.X_WM;
      const Eigen::Matrix3d R_EM = optical_to_eye * X_CM.linear();
      const Eigen::Vector3d p_EM = optical_to_eye * X_CM.translation();
      const float color[3] = {mesh.color.r / 255.0f, mesh.color.g / 255.0f,
                              mesh.color.b / 255.0f};
      const std::array<float, 3> offset = TextureOffset(mesh.texture.seed);
      const double inverse_scale = 1.0 / mesh.texture.scale_m;
      const auto code = static_cast<float>(mesh.texture.pattern);
      const auto first = static_cast<std::uint32_t>(vertices.size());
      for (std::size_t i = 0; i < mesh.positions_m.size(); ++i) {
        const Eigen::Vector3d p_M = mesh.positions_m[i].cast<double>();
        const Eigen::Vector3f p = (R_EM * p_M + p_EM).cast<float>();
        const Eigen::Vector3f n = (R_EM * mesh.normals[i].cast<double>()).cast<float>();
        const Eigen::Vector3f q =
            (inverse_scale * p_M + Eigen::Vector3d(offset[0], offset[1], offset[2])).cast<float>();
        vertices.push_back({{p.x(), p.y(), p.z()},
                            {n.x(), n.y(), n.z()},
                            {color[0], color[1], color[2]},
                            {q.x(), q.y(), q.z()},
                            code});
      }
      for (const auto& triangle : mesh.triangles) {
        for (std::uint32_t index : triangle) {
          PCCBF_DEMAND(index < mesh.positions_m.size());
          indices.push_back(first + index);
        }
      }
    }
  }
};

SceneRenderer::SceneRenderer(EglContext* context, SceneRendererConfig config)
    : impl_(std::make_unique<Impl>()) {
  PCCBF_DEMAND(context != nullptr);
  config.Validate();
  impl_->config = config;
  context->MakeCurrent();
  const std::string fragment_shader =
      std::string(kFragmentShaderHead) + internal::kSurfaceTextureGlsl + kFragmentShaderMain;
  impl_->program = internal::BuildGlProgram(kVertexShader, fragment_shader.c_str());
  impl_->context = context;
  glGenVertexArrays(1, &impl_->vertex_array);
  glGenBuffers(1, &impl_->vertex_buffer);
  glGenBuffers(1, &impl_->index_buffer);
  glBindVertexArray(impl_->vertex_array);
  glBindBuffer(GL_ARRAY_BUFFER, impl_->vertex_buffer);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, impl_->index_buffer);
  for (GLuint attribute = 0; attribute < 5; ++attribute) {
    glEnableVertexAttribArray(attribute);
    glVertexAttribPointer(attribute, attribute < 4 ? 3 : 1, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(attribute * 3 * sizeof(float)));
  }
  glBindVertexArray(0);
}

SceneRenderer::~SceneRenderer() = default;
SceneRenderer::SceneRenderer(SceneRenderer&&) noexcept = default;
SceneRenderer& SceneRenderer::operator=(SceneRenderer&&) noexcept = default;

const SceneRendererConfig& SceneRenderer::config() const { return impl_->config; }

void SceneRenderer::Render(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& X_WC,
                           const std::vector<MeshInstance>& meshes, DepthFrame* depth,
                           ColorFrame* color) {
  CheckIntrinsics(intrinsics);
  Impl& impl = *impl_;
  const SceneRendererConfig& config = impl.config;
  const int width = intrinsics.width_px;
  const int height = intrinsics.height_px;
  impl.context->BindFramebuffer(width, height);
  impl.Gather(X_WC, meshes);

  glClearColor(config.background.r / 255.0f, config.background.g / 255.0f,
               config.background.b / 255.0f, 1.0f);
  glClearDepth(1.0);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  if (!impl.indices.empty()) {
    glUseProgram(impl.program);
    const Eigen::Matrix4f projection =
        PinholeProjectionMatrix(intrinsics, config.near_m, config.far_m).cast<float>();
    glUniformMatrix4fv(glGetUniformLocation(impl.program, "projection"), 1, GL_FALSE,
                       projection.data());
    const Eigen::Matrix3d optical_to_eye = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    const Eigen::Vector3f to_light_E =
        (optical_to_eye * X_WC.linear().transpose() * config.to_light_W.normalized())
            .cast<float>();
    glUniform3f(glGetUniformLocation(impl.program, "to_light_E"), to_light_E.x(),
                to_light_E.y(), to_light_E.z());
    glUniform1f(glGetUniformLocation(impl.program, "ambient"),
                static_cast<float>(config.ambient));
    glBindVertexArray(impl.vertex_array);
    glBindBuffer(GL_ARRAY_BUFFER, impl.vertex_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(impl.vertices.size() * sizeof(Vertex)),
                 impl.vertices.data(), GL_STREAM_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(impl.indices.size() * sizeof(std::uint32_t)),
                 impl.indices.data(), GL_STREAM_DRAW);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(impl.indices.size()), GL_UNSIGNED_INT,
                   nullptr);
    glBindVertexArray(0);
  }

  const auto num_pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (depth != nullptr) {
    impl.depth_rows.resize(num_pixels);
    glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, impl.depth_rows.data());
    depth->width_px = width;
    depth->height_px = height;
    depth->depth_m.resize(num_pixels);
    // z_ndc = 2 d - 1 and z_C = 2 f n / ((f + n) - z_ndc (f - n)), the inverse of rows 3-4 of
    // the projection matrix.
    const double n = config.near_m;
    const double f = config.far_m;
    const float no_return = std::numeric_limits<float>::quiet_NaN();
    for (int row = 0; row < height; ++row) {
      const float* gl_row = impl.depth_rows.data() + static_cast<std::size_t>(height - 1 - row) * width;
      float* out = depth->depth_m.data() + static_cast<std::size_t>(row) * width;
      for (int col = 0; col < width; ++col) {
        const double d = gl_row[col];
        if (d >= 1.0) {
          out[col] = no_return;
          continue;
        }
        const double z_ndc = 2.0 * d - 1.0;
        out[col] = static_cast<float>(2.0 * f * n / ((f + n) - z_ndc * (f - n)));
      }
    }
  }
  if (color != nullptr) {
    const std::size_t row_bytes = static_cast<std::size_t>(width) * 3;
    impl.color_rows.resize(num_pixels * 3);
    glReadPixels(0, 0, width, height, GL_BGR, GL_UNSIGNED_BYTE, impl.color_rows.data());
    color->width_px = width;
    color->height_px = height;
    color->bgr.resize(num_pixels * 3);
    for (int row = 0; row < height; ++row) {
      std::memcpy(color->bgr.data() + static_cast<std::size_t>(row) * row_bytes,
                  impl.color_rows.data() + static_cast<std::size_t>(height - 1 - row) * row_bytes,
                  row_bytes);
    }
  }
}

}  // namespace pccbf::render
