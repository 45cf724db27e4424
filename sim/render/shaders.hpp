#pragma once
// The renderer's GLSL 3.30 programs: the depth pass (metric depth along the
// optical axis and the instance id per pixel) and the colour pass (lit,
// textured by value noise), their sources and their compile and link.

#include "sim/render/gl_functions.hpp"

namespace asaa::sim {

/// The depth pass program (a context must be current); throws
/// std::runtime_error with GL's log when it does not compile or link.
GLuint LinkDepthProgram(const Gl& gl);
/// The colour pass program, likewise.
GLuint LinkColorProgram(const Gl& gl);

}  // namespace asaa::sim
