#pragma once

// Building a GLSL program from a vertex and a fragment shader, shared by the simulator's
// renderer and the panel's world drawer. Only render/ .cpp files include this header; a current
// OpenGL 3.3 context is required.

#include <cstdint>

namespace pccbf::render::internal {

// Compiles and links the two shaders and returns the program's name. Shaders are ours, so a
// compile or link failure is our bug: it prints the log and aborts.
std::uint32_t BuildGlProgram(const char* vertex_source, const char* fragment_source);

}  // namespace pccbf::render::internal
