#include "render/internal/world_drawer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "common/error.hpp"

namespace pccbf::render::internal {
namespace {

// A unit cube corner is scaled by the half size, yawed and moved to the centre. Faces are
// shaded by a fixed rule, not a light: tops keep their exact colour (so pixel tests can look
// for it), sides are darker by their direction and bottoms darker still; flat cuboids (the
// grid, ribbons) are unshaded so that their edges seen at grazing angles do not draw dark lines.
constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 corner;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 center;
layout(location = 3) in vec3 half_size;
layout(location = 4) in vec2 cos_sin;
layout(location = 5) in vec3 color;
uniform mat4 view_projection;
flat out vec3 frag_color;
void main() {
  vec3 p = corner * half_size;
  vec3 p_W = center + vec3(cos_sin.x * p.x - cos_sin.y * p.y, cos_sin.y * p.x + cos_sin.x * p.y, p.z);
  vec2 n = vec2(cos_sin.x * normal.x - cos_sin.y * normal.y, cos_sin.y * normal.x + cos_sin.x * normal.y);
  float shade = normal.z > 0.5 ? 1.0 : (normal.z < -0.5 ? 0.5 : 0.75 + 0.1 * n.x + 0.06 * n.y);
  if (half_size.z < 0.005) shade = 1.0;
  frag_color = color * shade;
  gl_Position = view_projection * vec4(p_W, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
flat in vec3 frag_color;
out vec4 out_color;
void main() { out_color = vec4(frag_color, 1.0); }
)";

GLuint Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    std::fprintf(stderr, "pccbf: shader compile log: %s\n", log);
  }
  PCCBF_DEMAND(ok == GL_TRUE);
  return shader;
}

// 6 faces x 4 corners: position in [-1, 1]^3 and the face normal. The top face (+z) comes
// first so that the top view can draw its 6 indices alone.
struct CubeVertex {
  float corner[3];
  float normal[3];
};

void MakeCube(std::vector<CubeVertex>* vertices, std::vector<std::uint32_t>* indices) {
  const float normals[6][3] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  for (const auto& n : normals) {
    // Two axes spanning the face, ordered so that the corners wind counter-clockwise seen
    // from outside (u x v = n).
    int axis = 0;
    while (n[axis] == 0.0f) ++axis;
    const int a = (axis + 1) % 3;
    const int b = (axis + 2) % 3;
    const float sign = n[axis];
    const auto first = static_cast<std::uint32_t>(vertices->size());
    const float uv[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& c : uv) {
      CubeVertex v{};
      v.corner[axis] = sign;
      v.corner[a] = sign > 0 ? c[0] : c[1];
      v.corner[b] = sign > 0 ? c[1] : c[0];
      for (int i = 0; i < 3; ++i) v.normal[i] = n[i];
      vertices->push_back(v);
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) indices->push_back(first + i);
  }
}

}  // namespace

WorldDrawer::WorldDrawer() {
  const GLuint vertex = Compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fragment = Compile(GL_FRAGMENT_SHADER, kFragmentShader);
  program_ = glCreateProgram();
  glAttachShader(program_, vertex);
  glAttachShader(program_, fragment);
  glLinkProgram(program_);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = GL_FALSE;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  PCCBF_DEMAND(ok == GL_TRUE);
  view_projection_location_ = glGetUniformLocation(program_, "view_projection");

  std::vector<CubeVertex> vertices;
  std::vector<std::uint32_t> indices;
  MakeCube(&vertices, &indices);
  glGenVertexArrays(1, &vertex_array_);
  glGenBuffers(1, &cube_buffer_);
  glGenBuffers(1, &index_buffer_);
  glGenBuffers(1, &instance_buffer_);
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, cube_buffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(CubeVertex)),
               vertices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(CubeVertex),
                        reinterpret_cast<const void*>(offsetof(CubeVertex, corner)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(CubeVertex),
                        reinterpret_cast<const void*>(offsetof(CubeVertex, normal)));
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
               GL_STATIC_DRAW);
  for (GLuint attribute = 2; attribute <= 5; ++attribute) {
    glEnableVertexAttribArray(attribute);
    glVertexAttribDivisor(attribute, 1);
  }
  glBindVertexArray(0);
}

WorldDrawer::~WorldDrawer() {
  glDeleteBuffers(1, &cube_buffer_);
  glDeleteBuffers(1, &index_buffer_);
  glDeleteBuffers(1, &instance_buffer_);
  glDeleteVertexArrays(1, &vertex_array_);
  glDeleteProgram(program_);
}

void WorldDrawer::DrawRange(std::size_t first, std::size_t count, bool top_view) {
  if (count == 0) return;
  const std::size_t base = first * sizeof(Cuboid);
  const auto at = [base](std::size_t offset) {
    return reinterpret_cast<const void*>(base + offset);
  };
  glBindBuffer(GL_ARRAY_BUFFER, instance_buffer_);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(Cuboid), at(offsetof(Cuboid, center)));
  glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, sizeof(Cuboid), at(offsetof(Cuboid, half_size)));
  glVertexAttribPointer(4, 2, GL_FLOAT, GL_FALSE, sizeof(Cuboid), at(offsetof(Cuboid, cos_sin)));
  glVertexAttribPointer(5, 3, GL_FLOAT, GL_FALSE, sizeof(Cuboid), at(offsetof(Cuboid, color)));
  glDrawElementsInstanced(GL_TRIANGLES, top_view ? 6 : 36, GL_UNSIGNED_INT, nullptr,
                          static_cast<GLsizei>(count));
}

void WorldDrawer::Draw(const WorldGeometry& geometry, const Eigen::Matrix4d& view_projection,
                       int x_px, int y_px, int width_px, int height_px, const Rgb& background,
                       bool top_view) {
  glViewport(x_px, y_px, width_px, height_px);
  glScissor(x_px, y_px, width_px, height_px);
  glEnable(GL_SCISSOR_TEST);
  glClearColor(background[0] / 255.0f, background[1] / 255.0f, background[2] / 255.0f, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);

  glUseProgram(program_);
  const Eigen::Matrix4f m = view_projection.cast<float>();
  glUniformMatrix4fv(view_projection_location_, 1, GL_FALSE, m.data());
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, instance_buffer_);
  const std::vector<Cuboid>* parts[] = {&geometry.grid, &geometry.map, &geometry.overlay};
  std::size_t total = 0;
  for (const auto* part : parts) total += part->size();
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(total * sizeof(Cuboid)), nullptr,
               GL_STREAM_DRAW);
  std::size_t first = 0;
  for (const auto* part : parts) {
    glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(first * sizeof(Cuboid)),
                    static_cast<GLsizeiptr>(part->size() * sizeof(Cuboid)), part->data());
    first += part->size();
  }
  const std::size_t num_depth_tested = geometry.grid.size() + geometry.map.size();
  DrawRange(0, num_depth_tested, top_view);
  if (top_view) glDisable(GL_DEPTH_TEST);
  DrawRange(num_depth_tested, geometry.overlay.size(), top_view);
  glBindVertexArray(0);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
}

}  // namespace pccbf::render::internal
