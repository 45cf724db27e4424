#include "sim/render/gl_functions.hpp"

#include <stdexcept>

namespace asaa::sim {

void Gl::Load() {
#define ASAA_LOAD(type, name)                                         \
  name = reinterpret_cast<type>(OSMesaGetProcAddress("gl" #name));    \
  if (name == nullptr) throw std::runtime_error("OSMesa: no GL entry point gl" #name);
  ASAA_GL_FUNCS(ASAA_LOAD)
  ASAA_GL_BASE_FUNCS(ASAA_LOAD)
#undef ASAA_LOAD
}

}  // namespace asaa::sim
