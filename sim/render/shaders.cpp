#include "sim/render/shaders.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace asaa::sim {

namespace {

// the attributes and uniforms both vertex shaders declare: a vertex (position,
// normal, colour, instance and texture ids) and its part transform (o, mx, my,
// mz: identity for the static scene), the view-projection and the depth row
const char* kCommonVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec3 a_col;
layout(location = 3) in int a_inst;
layout(location = 4) in int a_tex;
layout(location = 5) in vec3 a_o;
layout(location = 6) in vec3 a_mx;
layout(location = 7) in vec3 a_my;
layout(location = 8) in vec3 a_mz;
uniform mat4 u_mvp;
uniform vec4 u_depth_row;
)";

// depth pass: depth along the optical axis and the instance id per pixel
const char* kDepthVs = R"(
out float v_depth;
flat out int v_inst;
void main() {
  vec3 pw = a_o + a_mx * a_pos.x + a_my * a_pos.y + a_mz * a_pos.z;
  v_depth = dot(u_depth_row.xyz, pw) + u_depth_row.w;
  v_inst = a_inst;
  gl_Position = u_mvp * vec4(pw, 1.0);
}
)";

const char* kDepthFs = R"(#version 330 core
in float v_depth;
flat in int v_inst;
layout(location = 0) out float o_depth;
layout(location = 1) out int o_inst;
void main() {
  o_depth = v_depth;
  o_inst = v_inst;
}
)";

// colour pass: lit, textured by value noise
const char* kColorVs = R"(
out vec3 v_pw;
out vec3 v_n;
out vec3 v_col;
flat out int v_tex;
void main() {
  vec3 pw = a_o + a_mx * a_pos.x + a_my * a_pos.y + a_mz * a_pos.z;
  v_pw = pw;
  v_n = normalize(a_mx * a_nrm.x + a_my * a_nrm.y + a_mz * a_nrm.z);
  v_col = a_col;
  v_tex = a_tex;
  gl_Position = u_mvp * vec4(pw, 1.0);
}
)";

const char* kColorFs = R"(#version 330 core
in vec3 v_pw;
in vec3 v_n;
in vec3 v_col;
flat in int v_tex;
uniform vec3 u_light;
layout(location = 0) out vec4 o_col;
float hash(ivec3 q) {
  uint h = uint(q.x) * 73856093u ^ uint(q.y) * 19349663u ^ uint(q.z) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return float(h & 0xffffu) / 65535.0;
}
float vnoise(vec3 x) {
  vec3 i = floor(x);
  vec3 f = x - i;
  f = f * f * (3.0 - 2.0 * f);
  ivec3 b = ivec3(i);
  float n000 = hash(b), n100 = hash(b + ivec3(1, 0, 0));
  float n010 = hash(b + ivec3(0, 1, 0)), n110 = hash(b + ivec3(1, 1, 0));
  float n001 = hash(b + ivec3(0, 0, 1)), n101 = hash(b + ivec3(1, 0, 1));
  float n011 = hash(b + ivec3(0, 1, 1)), n111 = hash(b + ivec3(1, 1, 1));
  return mix(mix(mix(n000, n100, f.x), mix(n010, n110, f.x), f.y),
             mix(mix(n001, n101, f.x), mix(n011, n111, f.x), f.y), f.z);
}
float pattern(int tex, vec3 p) {
  if (tex == 0) return 1.0;
  float s = 5.0 + 3.0 * float(tex % 4);
  float n = 0.5 * vnoise(p * s) + 0.3 * vnoise(p * s * 2.7 + 17.0) +
            0.2 * vnoise(p * s * 7.1 + 5.0);
  return 0.35 + 1.3 * n;
}
void main() {
  float lambert = max(dot(normalize(v_n), -u_light), 0.0);
  vec3 c = v_col * pattern(v_tex, v_pw) * (0.35 + 0.65 * lambert);
  o_col = vec4(clamp(c, 0.0, 1.0), 1.0);
}
)";

GLuint Compile(const Gl& gl, GLenum type, const std::string& src) {
  GLuint s = gl.CreateShader(type);
  const char* p = src.c_str();
  gl.ShaderSource(s, 1, &p, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::array<char, 4096> log{};
    gl.GetShaderInfoLog(s, static_cast<GLsizei>(log.size()), nullptr, log.data());
    throw std::runtime_error(std::string("renderer: shader compile failed: ") + log.data());
  }
  return s;
}

GLuint Link(const Gl& gl, const std::string& vs, const std::string& fs) {
  GLuint v = Compile(gl, GL_VERTEX_SHADER, vs), f = Compile(gl, GL_FRAGMENT_SHADER, fs);
  GLuint p = gl.CreateProgram();
  gl.AttachShader(p, v);
  gl.AttachShader(p, f);
  gl.LinkProgram(p);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::array<char, 4096> log{};
    gl.GetProgramInfoLog(p, static_cast<GLsizei>(log.size()), nullptr, log.data());
    throw std::runtime_error(std::string("renderer: program link failed: ") + log.data());
  }
  return p;
}

}  // namespace

GLuint LinkDepthProgram(const Gl& gl) {
  const std::string common = kCommonVs;
  return Link(gl, common + kDepthVs, kDepthFs);
}

GLuint LinkColorProgram(const Gl& gl) {
  const std::string common = kCommonVs;
  return Link(gl, common + kColorVs, kColorFs);
}

}  // namespace asaa::sim
