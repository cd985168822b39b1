#include "render/internal/world_drawer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstddef>

#include "render/internal/gl_program.hpp"

namespace pccbf::render::internal {
namespace {

// Face f of the unit cube spans n + a u + b v for a, b in [-1, 1], with u x v = n so that the
// strip (-1,-1), (1,-1), (-1,1), (1,1) winds counter-clockwise seen from outside. The corner is
// scaled by the half size, yawed and moved to the centre. Faces are shaded by a fixed rule,
// not a light: tops keep their exact colour (so pixel tests can look for it), sides are darker
// by their direction and bottoms darker still.
constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 center;
layout(location = 1) in vec3 half_size;
layout(location = 2) in vec2 cos_sin;
layout(location = 3) in vec3 color;
layout(location = 4) in float face;
uniform mat4 view_projection;
flat out vec3 frag_color;
const vec3 kNormal[6] = vec3[6](vec3(0, 0, 1), vec3(0, 0, -1), vec3(1, 0, 0), vec3(-1, 0, 0),
                                vec3(0, 1, 0), vec3(0, -1, 0));
const vec3 kU[6] = vec3[6](vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 1, 0), vec3(0, 0, 1),
                           vec3(0, 0, 1), vec3(1, 0, 0));
const vec3 kV[6] = vec3[6](vec3(0, 1, 0), vec3(1, 0, 0), vec3(0, 0, 1), vec3(0, 1, 0),
                           vec3(1, 0, 0), vec3(0, 0, 1));
void main() {
  int f = int(face);
  float a = (gl_VertexID & 1) != 0 ? 1.0 : -1.0;
  float b = (gl_VertexID & 2) != 0 ? 1.0 : -1.0;
  vec3 normal = kNormal[f];
  vec3 p = (normal + a * kU[f] + b * kV[f]) * half_size;
  vec3 p_W = center + vec3(cos_sin.x * p.x - cos_sin.y * p.y, cos_sin.y * p.x + cos_sin.x * p.y, p.z);
  vec2 n = vec2(cos_sin.x * normal.x - cos_sin.y * normal.y, cos_sin.y * normal.x + cos_sin.x * normal.y);
  float shade = normal.z > 0.5 ? 1.0 : (normal.z < -0.5 ? 0.5 : 0.75 + 0.1 * n.x + 0.06 * n.y);
  frag_color = color * shade;
  gl_Position = view_projection * vec4(p_W, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
flat in vec3 frag_color;
out vec4 out_color;
void main() { out_color = vec4(frag_color, 1.0); }
)";

// Outward normals of the faces in the cuboid's frame, in CuboidFace order.
constexpr double kNormals[6][3] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};

// Appends the faces of `cuboids` that a camera at eye_W (or, without one, looking straight
// down) can see.
void AppendVisibleFaces(const std::vector<Cuboid>& cuboids,
                        const std::optional<Eigen::Vector3d>& eye_W,
                        std::vector<WorldDrawer::Face>* faces) {
  for (const Cuboid& c : cuboids) {
    const bool flat = c.half_size[2] < kFlatHalfHeight_m;
    for (int f = 0; f < 6; ++f) {
      if ((c.hidden_faces >> f) & 1) continue;
      if ((flat || !eye_W) && f != 0) continue;
      if (eye_W) {
        // The face is seen if the eye lies on its outer side: n . (eye - point on face) > 0.
        const double nx = c.cos_sin[0] * kNormals[f][0] - c.cos_sin[1] * kNormals[f][1];
        const double ny = c.cos_sin[1] * kNormals[f][0] + c.cos_sin[0] * kNormals[f][1];
        const double nz = kNormals[f][2];
        const double offset = std::abs(kNormals[f][0]) * c.half_size[0] +
                              std::abs(kNormals[f][1]) * c.half_size[1] +
                              std::abs(kNormals[f][2]) * c.half_size[2];
        const double side = nx * (eye_W->x() - c.center[0]) + ny * (eye_W->y() - c.center[1]) +
                            nz * (eye_W->z() - c.center[2]) - offset;
        if (side <= 0.0) continue;
      }
      WorldDrawer::Face face;
      for (int i = 0; i < 3; ++i) {
        face.center[i] = c.center[i];
        face.half_size[i] = c.half_size[i];
        face.color[i] = c.color[i];
      }
      face.cos_sin[0] = c.cos_sin[0];
      face.cos_sin[1] = c.cos_sin[1];
      face.face = static_cast<float>(f);
      faces->push_back(face);
    }
  }
}

}  // namespace

WorldDrawer::WorldDrawer() {
  program_ = BuildGlProgram(kVertexShader, kFragmentShader);
  view_projection_location_ = glGetUniformLocation(program_, "view_projection");

  glGenVertexArrays(1, &vertex_array_);
  glGenBuffers(1, &instance_buffer_);
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, instance_buffer_);
  const struct {
    GLint size;
    std::size_t offset;
  } attributes[] = {{3, offsetof(Face, center)},
                    {3, offsetof(Face, half_size)},
                    {2, offsetof(Face, cos_sin)},
                    {3, offsetof(Face, color)},
                    {1, offsetof(Face, face)}};
  for (GLuint i = 0; i < 5; ++i) {
    glEnableVertexAttribArray(i);
    glVertexAttribPointer(i, attributes[i].size, GL_FLOAT, GL_FALSE, sizeof(Face),
                          reinterpret_cast<const void*>(attributes[i].offset));
    glVertexAttribDivisor(i, 1);
  }
  glBindVertexArray(0);
}

WorldDrawer::~WorldDrawer() {
  glDeleteBuffers(1, &instance_buffer_);
  glDeleteVertexArrays(1, &vertex_array_);
  glDeleteProgram(program_);
}

void WorldDrawer::Draw(const WorldGeometry& geometry, const Eigen::Matrix4d& view_projection,
                       const std::optional<Eigen::Vector3d>& eye_W, int x_px, int y_px,
                       int width_px, int height_px, const Rgb& background) {
  faces_.clear();
  AppendVisibleFaces(geometry.grid, eye_W, &faces_);
  AppendVisibleFaces(geometry.map, eye_W, &faces_);
  const std::size_t num_depth_tested = faces_.size();
  AppendVisibleFaces(geometry.overlay, eye_W, &faces_);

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
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(faces_.size() * sizeof(Face)),
               faces_.data(), GL_STREAM_DRAW);
  if (eye_W) {
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(faces_.size()));
  } else {
    // The map first, depth-tested; then the overlay painted in order. Attribute offsets
    // start the second draw at its first face (GL 3.3 has no base instance).
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(num_depth_tested));
    glDisable(GL_DEPTH_TEST);
    const std::size_t base = num_depth_tested * sizeof(Face);
    const std::size_t offsets[] = {offsetof(Face, center), offsetof(Face, half_size),
                                   offsetof(Face, cos_sin), offsetof(Face, color),
                                   offsetof(Face, face)};
    const GLint sizes[] = {3, 3, 2, 3, 1};
    for (GLuint i = 0; i < 5; ++i) {
      glVertexAttribPointer(i, sizes[i], GL_FLOAT, GL_FALSE, sizeof(Face),
                            reinterpret_cast<const void*>(base + offsets[i]));
    }
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4,
                          static_cast<GLsizei>(faces_.size() - num_depth_tested));
    for (GLuint i = 0; i < 5; ++i) {
      glVertexAttribPointer(i, sizes[i], GL_FLOAT, GL_FALSE, sizeof(Face),
                            reinterpret_cast<const void*>(offsets[i]));
    }
  }
  glBindVertexArray(0);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
}

}  // namespace pccbf::render::internal
