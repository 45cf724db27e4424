#include "sim/render/renderer.hpp"
#include "core/units.hpp"

#include <GL/osmesa.h>  // pulls gl.h and glext.h (PFNGL...PROC typedefs)

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace asaa::sim {

namespace {

using ::asaa::core::kPi;

// the GL 3.3 entry points we use, loaded with OSMesaGetProcAddress (no GLEW)
#define ASAA_GL_FUNCS(X)                                        \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                  \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                  \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)            \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                            \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                            \
  X(PFNGLBUFFERDATAPROC, BufferData)                            \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                      \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)          \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer)        \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)  \
  X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)          \
  X(PFNGLVERTEXATTRIB3FPROC, VertexAttrib3f)                    \
  X(PFNGLCREATESHADERPROC, CreateShader)                        \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                        \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                      \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                          \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                      \
  X(PFNGLATTACHSHADERPROC, AttachShader)                        \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                          \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                        \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)              \
  X(PFNGLDELETESHADERPROC, DeleteShader)                        \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                      \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                            \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)            \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                              \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                              \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                  \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                  \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)  \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)    \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)            \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)          \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)          \
  X(PFNGLDRAWBUFFERSPROC, DrawBuffers)                          \
  X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv)                      \
  X(PFNGLCLEARBUFFERIVPROC, ClearBufferiv)                      \
  X(PFNGLDRAWELEMENTSINSTANCEDPROC, DrawElementsInstanced)      \
  X(PFNGLMULTIDRAWELEMENTSPROC, MultiDrawElements)

using PfnViewport = void (*)(GLint, GLint, GLsizei, GLsizei);
using PfnEnable = void (*)(GLenum);
using PfnCullFace = void (*)(GLenum);
using PfnDepthFunc = void (*)(GLenum);
using PfnDrawArrays = void (*)(GLenum, GLint, GLsizei);
using PfnReadBuffer = void (*)(GLenum);
using PfnReadPixels = void (*)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*);
using PfnPixelStorei = void (*)(GLenum, GLint);
using PfnGetError = GLenum (*)();
using PfnFinish = void (*)();

#define ASAA_GL_BASE_FUNCS(X)   \
  X(PfnViewport, Viewport)      \
  X(PfnEnable, Enable)          \
  X(PfnEnable, Disable)         \
  X(PfnCullFace, CullFace)      \
  X(PfnCullFace, FrontFace)     \
  X(PfnDepthFunc, DepthFunc)    \
  X(PfnDrawArrays, DrawArrays)  \
  X(PfnReadBuffer, ReadBuffer)  \
  X(PfnReadPixels, ReadPixels)  \
  X(PfnPixelStorei, PixelStorei) \
  X(PfnGetError, GetError)      \
  X(PfnFinish, Finish)

struct Gl {
#define ASAA_DECLARE(type, name) type name = nullptr;
  ASAA_GL_FUNCS(ASAA_DECLARE)
  ASAA_GL_BASE_FUNCS(ASAA_DECLARE)
#undef ASAA_DECLARE

  void Load() {
#define ASAA_LOAD(type, name)                                                          \
  name = reinterpret_cast<type>(OSMesaGetProcAddress("gl" #name));                      \
  if (name == nullptr) throw std::runtime_error("OSMesa: no GL entry point gl" #name);
    ASAA_GL_FUNCS(ASAA_LOAD)
    ASAA_GL_BASE_FUNCS(ASAA_LOAD)
#undef ASAA_LOAD
  }
};

// static geometry vertex
struct Vtx {
  float p[3];
  float n[3];
  float c[3];
  int32_t inst;
  int32_t tex;
};

// unit-mesh vertex (pedestrian parts)
struct UnitVtx {
  float p[3];
  float n[3];
};

// one pedestrian part instance: world = o + mx * x + my * y + mz * z
struct PartInst {
  float o[3];
  float mx[3];
  float my[3];
  float mz[3];
  float c[3];
  int32_t inst;
  int32_t tex;
};

constexpr int kGroundTexture = 1;      // the ground is textured (asphalt) for stereo
constexpr int kPedestrianTexture = 2;  // clothing
constexpr int kPedCylinderSegments = 12;
constexpr int kPedSphereRings = 6;
constexpr int kPedSphereSectors = 10;
// depth culling's margin beyond DepthIdFrame::cull_depth_m: above the z-buffer's
// resolution (depth^2 / (near 2^24): 1.1 mm at 30 m with near 0.05 m) and the
// float error of the depth written, at the depths the sensors cull at (m)
constexpr double kCullSlack = 0.05;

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

Eigen::Vector3d PedColor(int id) {
  static constexpr std::array<std::array<double, 3>, 8> kPalette{{{0.80, 0.20, 0.20},
                                                                  {0.20, 0.35, 0.75},
                                                                  {0.20, 0.60, 0.25},
                                                                  {0.85, 0.70, 0.20},
                                                                  {0.55, 0.25, 0.60},
                                                                  {0.90, 0.50, 0.15},
                                                                  {0.25, 0.25, 0.25},
                                                                  {0.85, 0.85, 0.85}}};
  const auto& c = kPalette[static_cast<size_t>(((id % 8) + 8) % 8)];
  return {c[0], c[1], c[2]};
}

// appends triangle (a, b, c) to `out`, wound counter-clockwise seen from `outward`
template <typename V>
void AddTri(V a, V b, V c, const Eigen::Vector3d& outward, std::vector<V>* out) {
  const Eigen::Vector3d pa(a.p[0], a.p[1], a.p[2]), pb(b.p[0], b.p[1], b.p[2]),
      pc(c.p[0], c.p[1], c.p[2]);
  if ((pb - pa).cross(pc - pa).dot(outward) < 0.0) std::swap(b, c);
  out->push_back(a);
  out->push_back(b);
  out->push_back(c);
}

Vtx MakeVtx(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& c,
            int inst, int tex) {
  Vtx v{};
  for (int i = 0; i < 3; ++i) {
    v.p[i] = static_cast<float>(p[i]);
    v.n[i] = static_cast<float>(n[i]);
    v.c[i] = static_cast<float>(c[i]);
  }
  v.inst = inst;
  v.tex = tex;
  return v;
}

UnitVtx MakeUnit(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  UnitVtx v{};
  for (int i = 0; i < 3; ++i) {
    v.p[i] = static_cast<float>(p[i]);
    v.n[i] = static_cast<float>(n[i]);
  }
  return v;
}

// polygon radius whose deviation from the true circle is symmetric (+-)
double SymmetricRadius(double r, int segments) {
  return 2.0 * r / (1.0 + std::cos(kPi / segments));
}

void AddQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d, const Eigen::Vector3d& n, const Eigen::Vector3d& col,
             int inst, int tex, std::vector<Vtx>* out) {
  AddTri(MakeVtx(a, n, col, inst, tex), MakeVtx(b, n, col, inst, tex),
         MakeVtx(c, n, col, inst, tex), n, out);
  AddTri(MakeVtx(a, n, col, inst, tex), MakeVtx(c, n, col, inst, tex),
         MakeVtx(d, n, col, inst, tex), n, out);
}

// a contiguous run of static vertices (one ground tile or one object) and
// its bounding sphere, for frustum culling; after indexing, first and count
// are in the index buffer
struct Range {
  GLint first = 0;
  GLsizei count = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double r = 0.0;
};

// the triangle list soup[first, first + count) as unique vertices appended to
// `verts` and indices appended to `idx`, same triangles in the same order
// (llvmpipe then shades each vertex once, not once per triangle); returns
// the index of the first new index
template <typename V>
size_t AppendIndexed(const std::vector<V>& soup, size_t first, size_t count, std::vector<V>* verts,
                     std::vector<uint32_t>* idx) {
  static_assert(std::is_trivially_copyable_v<V>, "vertices are compared bytewise");
  auto less = [](const V& a, const V& b) { return std::memcmp(&a, &b, sizeof(V)) < 0; };
  std::map<V, uint32_t, decltype(less)> seen(less);
  const size_t start = idx->size();
  for (size_t i = first; i < first + count; ++i) {
    const auto it = seen.find(soup[i]);
    if (it != seen.end()) {
      idx->push_back(it->second);
      continue;
    }
    const auto k = static_cast<uint32_t>(verts->size());
    seen.emplace(soup[i], k);
    verts->push_back(soup[i]);
    idx->push_back(k);
  }
  return start;
}

void CloseRange(const std::vector<Vtx>& v, size_t first, std::vector<Range>* ranges) {
  if (v.size() == first) return;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (size_t i = first; i < v.size(); ++i) {
    const Eigen::Vector3d p(v[i].p[0], v[i].p[1], v[i].p[2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Range r;
  r.first = static_cast<GLint>(first);
  r.count = static_cast<GLsizei>(v.size() - first);
  r.c = 0.5 * (lo + hi);
  r.r = 0.5 * (hi - lo).norm() + 1e-3;
  ranges->push_back(r);
}

void BuildStatic(const WorldConfig& world, std::vector<Vtx>* out, std::vector<Range>* ranges) {
  // ground: tiles of at most 4 m so that interpolation stays well conditioned
  const Eigen::Vector2d lo = world.bounds.min, hi = world.bounds.max;
  if (hi.x() > lo.x() && hi.y() > lo.y()) {
    const int nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / 4.0)));
    const int ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / 4.0)));
    const double dx = (hi.x() - lo.x()) / nx, dy = (hi.y() - lo.y()) / ny;
    const Eigen::Vector3d up(0, 0, 1);
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        const double x0 = lo.x() + i * dx, y0 = lo.y() + j * dy;
        const size_t first = out->size();
        AddQuad({x0, y0, 0}, {x0 + dx, y0, 0}, {x0 + dx, y0 + dy, 0}, {x0, y0 + dy, 0}, up,
                world.ground_color, kInstanceGround, kGroundTexture, out);
        CloseRange(*out, first, ranges);
      }
    }
  }
  for (size_t k = 0; k < world.objects.size(); ++k) {
    const ObjectConfig& o = world.objects[k];
    const size_t first = out->size();
    const int inst = StaticInstance(static_cast<int>(k));
    const double yaw = o.yaw_deg * kPi / 180.0;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (o.type == "box") {
      const Eigen::Vector3d h = 0.5 * o.size;
      auto corner = [&](double sx, double sy, double sz) -> Eigen::Vector3d {
        return o.position + R * Eigen::Vector3d(sx * h.x(), sy * h.y(), sz * h.z());
      };
      for (int axis = 0; axis < 3; ++axis) {
        for (int s = -1; s <= 1; s += 2) {
          Eigen::Vector3d n_local = Eigen::Vector3d::Zero();
          n_local[axis] = s;
          const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
          std::array<Eigen::Vector3d, 4> q;
          const std::array<std::array<int, 2>, 4> signs{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
          for (int c = 0; c < 4; ++c) {
            Eigen::Vector3d sv;
            sv[axis] = s;
            sv[a1] = signs[static_cast<size_t>(c)][0];
            sv[a2] = signs[static_cast<size_t>(c)][1];
            q[static_cast<size_t>(c)] = corner(sv.x(), sv.y(), sv.z());
          }
          AddQuad(q[0], q[1], q[2], q[3], R * n_local, o.color, inst, o.texture, out);
        }
      }
    } else {  // cylinder, vertical, centred on position
      // segments so that the polygon deviates at most ~0.25 mm from the circle
      const double tol = 0.00025;
      int n = static_cast<int>(std::ceil(kPi / std::acos(std::max(-1.0, 1.0 - 2.0 * tol / o.radius))));
      n = std::clamp(n, 12, 128);
      const double rv = SymmetricRadius(o.radius, n);
      const double z0 = o.position.z() - 0.5 * o.height, z1 = o.position.z() + 0.5 * o.height;
      const Eigen::Vector3d c0(o.position.x(), o.position.y(), z0), c1(o.position.x(), o.position.y(), z1);
      for (int i = 0; i < n; ++i) {
        const double t0 = yaw + 2.0 * kPi * i / n, t1 = yaw + 2.0 * kPi * (i + 1) / n;
        const Eigen::Vector3d d0(std::cos(t0), std::sin(t0), 0), d1(std::cos(t1), std::sin(t1), 0);
        const Eigen::Vector3d dm = (d0 + d1).normalized();
        const Eigen::Vector3d p00 = c0 + rv * d0, p01 = c0 + rv * d1, p10 = c1 + rv * d0,
                              p11 = c1 + rv * d1;
        AddTri(MakeVtx(p00, d0, o.color, inst, o.texture), MakeVtx(p01, d1, o.color, inst, o.texture),
               MakeVtx(p11, d1, o.color, inst, o.texture), dm, out);
        AddTri(MakeVtx(p00, d0, o.color, inst, o.texture), MakeVtx(p11, d1, o.color, inst, o.texture),
               MakeVtx(p10, d0, o.color, inst, o.texture), dm, out);
        const Eigen::Vector3d up(0, 0, 1);
        AddTri(MakeVtx(c1, up, o.color, inst, o.texture), MakeVtx(p10, up, o.color, inst, o.texture),
               MakeVtx(p11, up, o.color, inst, o.texture), up, out);
        AddTri(MakeVtx(c0, -up, o.color, inst, o.texture), MakeVtx(p00, -up, o.color, inst, o.texture),
               MakeVtx(p01, -up, o.color, inst, o.texture), -up, out);
      }
    }
    CloseRange(*out, first, ranges);
  }
}

// unit cylinder (radius 1, z in [0, 1]) and unit sphere, counter-clockwise outward
void BuildUnitMeshes(std::vector<UnitVtx>* out, int* cyl_count, int* sph_count) {
  const int n = kPedCylinderSegments;
  const double rv = SymmetricRadius(1.0, n);
  for (int i = 0; i < n; ++i) {
    const double t0 = 2.0 * kPi * i / n, t1 = 2.0 * kPi * (i + 1) / n;
    const Eigen::Vector3d d0(std::cos(t0), std::sin(t0), 0), d1(std::cos(t1), std::sin(t1), 0);
    const Eigen::Vector3d dm = (d0 + d1).normalized(), up(0, 0, 1);
    const Eigen::Vector3d p00 = rv * d0, p01 = rv * d1, p10 = rv * d0 + up, p11 = rv * d1 + up;
    AddTri(MakeUnit(p00, d0), MakeUnit(p01, d1), MakeUnit(p11, d1), dm, out);
    AddTri(MakeUnit(p00, d0), MakeUnit(p11, d1), MakeUnit(p10, d0), dm, out);
    AddTri(MakeUnit(up, up), MakeUnit(p10, up), MakeUnit(p11, up), up, out);
    AddTri(MakeUnit(Eigen::Vector3d::Zero(), -up), MakeUnit(p00, -up), MakeUnit(p01, -up), -up, out);
  }
  *cyl_count = static_cast<int>(out->size());
  const int rings = kPedSphereRings, sectors = kPedSphereSectors;
  auto sp = [&](int r, int s) -> Eigen::Vector3d {
    const double th = kPi * r / rings, ph = 2.0 * kPi * s / sectors;
    return {std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
  };
  const double scale = SymmetricRadius(1.0, sectors);
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      const Eigen::Vector3d a = sp(r, s), b = sp(r + 1, s), c = sp(r + 1, s + 1), d = sp(r, s + 1);
      const Eigen::Vector3d out_dir = (a + b + c + d).normalized();
      if (r != rings - 1) AddTri(MakeUnit(scale * a, a), MakeUnit(scale * b, b), MakeUnit(scale * c, c), out_dir, out);
      if (r != 0) AddTri(MakeUnit(scale * a, a), MakeUnit(scale * c, c), MakeUnit(scale * d, d), out_dir, out);
    }
  }
  *sph_count = static_cast<int>(out->size()) - *cyl_count;
}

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

void* Offset(size_t bytes) { return reinterpret_cast<void*>(bytes); }

}  // namespace

std::vector<BodyPart> PedestrianParts(const PedestrianState& ped) {
  const double h = ped.height_m, r = ped.radius_m;
  double yaw = 0.0;
  if (ped.v_W.norm() > 0.05) yaw = std::atan2(ped.v_W.y(), ped.v_W.x());
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d base(ped.p_W.x(), ped.p_W.y(), 0.0);
  std::vector<BodyPart> parts;
  parts.reserve(4);
  const double hip_z = 0.48 * h, leg_len = 0.48 * h, leg_r = 0.3 * r, swing = 0.35;
  for (int side = -1; side <= 1; side += 2) {
    const double th = side * swing * std::sin(ped.gait_phase);
    // unit z of the leg points from the foot up to the hip
    const Eigen::Vector3d up_leg(-std::sin(th), 0.0, std::cos(th));
    const Eigen::Vector3d hip(0.0, side * 0.4 * r, hip_z);
    const Eigen::Vector3d foot = hip - leg_len * up_leg;
    const Eigen::Vector3d ex(std::cos(th), 0.0, std::sin(th)), ey(0, 1, 0);
    BodyPart p;
    p.shape = BodyPart::Shape::kCylinder;
    p.M_WU.linear().col(0) = R * ex * leg_r;
    p.M_WU.linear().col(1) = R * ey * leg_r;
    p.M_WU.linear().col(2) = R * up_leg * leg_len;
    p.M_WU.translation() = base + R * foot;
    parts.push_back(p);
  }
  {  // torso: elliptic cylinder, wider across the shoulders
    BodyPart p;
    p.shape = BodyPart::Shape::kCylinder;
    p.M_WU.linear().col(0) = R * Eigen::Vector3d::UnitX() * (0.55 * r);
    p.M_WU.linear().col(1) = R * Eigen::Vector3d::UnitY() * (0.95 * r);
    p.M_WU.linear().col(2) = Eigen::Vector3d::UnitZ() * (0.34 * h);
    p.M_WU.translation() = base + Eigen::Vector3d(0, 0, hip_z);
    parts.push_back(p);
  }
  {  // head
    const double hr = 0.09 * h;
    BodyPart p;
    p.shape = BodyPart::Shape::kSphere;
    p.M_WU.linear() = Eigen::Matrix3d::Identity() * hr;
    p.M_WU.translation() = base + Eigen::Vector3d(0, 0, h - hr);
    parts.push_back(p);
  }
  return parts;
}

Eigen::Matrix4d ProjectionFromIntrinsics(const core::CameraIntrinsics& K, double n, double f) {
  const double W = K.width, H = K.height;
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  // acting on p_C = (x forward, y left, z up, 1); clip w = x (depth)
  M(0, 0) = 2.0 * K.cx / W - 1.0;
  M(0, 1) = -2.0 * K.fx / W;
  // rows flipped: y_ndc = 2 v / H - 1, so memory row 0 is the image top
  M(1, 0) = 2.0 * K.cy / H - 1.0;
  M(1, 2) = -2.0 * K.fy / H;
  M(2, 0) = (f + n) / (f - n);
  M(2, 3) = -2.0 * f * n / (f - n);
  M(3, 0) = 1.0;
  return M;
}

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<uint32_t> dummy;  // the context's default framebuffer (unused)
  Gl gl;
  double near_m = 0.05, far_m = 30.0;
  Eigen::Vector3d light_dir{0, 0, -1};
  Eigen::Vector3d sky{0.7, 0.8, 0.95};
  GLuint prog_depth = 0, prog_color = 0;
  GLint depth_mvp = -1, depth_row = -1, color_mvp = -1, color_row = -1, color_light = -1;
  GLuint vao_static = 0, vbo_static = 0, ebo_static = 0;
  GLuint vao_ped = 0, vbo_unit = 0, ebo_unit = 0, vbo_inst = 0;
  GLuint fbo_depth = 0, fbo_color = 0;
  GLuint rb_depth_f = 0, rb_inst = 0, rb_zbuf = 0, rb_rgba = 0;
  int static_triangles = 0;
  int cyl_count = 0, sph_count = 0;  // indices of the unit cylinder, then the sphere
  int n_cyl_inst = 0, n_sph_inst = 0;
  std::vector<Range> ranges;
  std::vector<const void*> firsts;  // byte offsets into ebo_static
  std::vector<GLsizei> counts;
  bool id_target_on = true;  // fbo_depth draws into its instance target
  // pedestrians of SetPedestrians: parts, bounding spheres
  struct PedEntry {
    Eigen::Vector3d c;
    double r;
    std::vector<PartInst> cyl, sph;
  };
  std::vector<PedEntry> peds;
  std::vector<PartInst> inst_scratch;
  std::vector<uint8_t> rgba_scratch;
  // the instance buffer of the last id frame while depth-only frames go out
  // with none: handed back whole, so the next id frame needs no zero-fill
  std::vector<int32_t> spare_instance;

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(ctx, dummy.data(), GL_UNSIGNED_BYTE, 4, 4))
      throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
  }

  void SetInstancePointers(size_t first) {
    const GLsizei st = sizeof(PartInst);
    const size_t b = first * sizeof(PartInst);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_inst);
    gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, st, Offset(b + offsetof(PartInst, c)));
    gl.VertexAttribIPointer(3, 1, GL_INT, st, Offset(b + offsetof(PartInst, inst)));
    gl.VertexAttribIPointer(4, 1, GL_INT, st, Offset(b + offsetof(PartInst, tex)));
    gl.VertexAttribPointer(5, 3, GL_FLOAT, GL_FALSE, st, Offset(b + offsetof(PartInst, o)));
    gl.VertexAttribPointer(6, 3, GL_FLOAT, GL_FALSE, st, Offset(b + offsetof(PartInst, mx)));
    gl.VertexAttribPointer(7, 3, GL_FLOAT, GL_FALSE, st, Offset(b + offsetof(PartInst, my)));
    gl.VertexAttribPointer(8, 3, GL_FLOAT, GL_FALSE, st, Offset(b + offsetof(PartInst, mz)));
  }

  // objects whose bounding sphere is wholly beyond cull_depth_m (+ kCullSlack) are not drawn
  void DrawScene(GLint mvp_loc, GLint row_loc, const Eigen::Isometry3d& T_WC,
                 const core::CameraIntrinsics& K,
                 double cull_depth_m = std::numeric_limits<double>::infinity()) {
    const Eigen::Isometry3d T_CW = T_WC.inverse();
    const Eigen::Matrix4f mvp =
        (ProjectionFromIntrinsics(K, near_m, far_m) * T_CW.matrix()).cast<float>();
    gl.UniformMatrix4fv(mvp_loc, 1, GL_FALSE, mvp.data());
    gl.Uniform4f(row_loc, static_cast<float>(T_CW(0, 0)), static_cast<float>(T_CW(0, 1)),
                 static_cast<float>(T_CW(0, 2)), static_cast<float>(T_CW(0, 3)));
    // frustum culling of bounding spheres (conservative), and depth culling:
    // a culled object's fragments all lie beyond cull + slack, so none can
    // win (nor tie, in the 24-bit z-buffer or the float depth) at a pixel
    // whose depth is at most cull, nor lose to one that was culled
    const double beyond = cull_depth_m + kCullSlack;
    const double au = std::atan(std::max(K.cx, K.width - K.cx) / K.fx);
    const double av = std::atan(std::max(K.cy, K.height - K.cy) / K.fy);
    const double cu = std::cos(au), su = std::sin(au), cv = std::cos(av), sv = std::sin(av);
    auto visible = [&](const Eigen::Vector3d& c_W, double r) {
      const Eigen::Vector3d c = T_CW * c_W;
      if (c.x() < near_m - r || c.x() > far_m + r || c.x() - r > beyond) return false;
      if (std::abs(c.y()) * cu - c.x() * su > r) return false;
      if (std::abs(c.z()) * cv - c.x() * sv > r) return false;
      return true;
    };
    // static geometry: identity part transform through the generic attributes
    gl.VertexAttrib3f(5, 0.f, 0.f, 0.f);
    gl.VertexAttrib3f(6, 1.f, 0.f, 0.f);
    gl.VertexAttrib3f(7, 0.f, 1.f, 0.f);
    gl.VertexAttrib3f(8, 0.f, 0.f, 1.f);
    firsts.clear();
    counts.clear();
    GLint merged_end = -1;  // index after the last run in firsts
    for (const Range& rg : ranges) {
      if (!visible(rg.c, rg.r)) continue;
      if (merged_end == rg.first) {
        counts.back() += rg.count;  // merge adjacent runs
      } else {
        firsts.push_back(Offset(static_cast<size_t>(rg.first) * sizeof(uint32_t)));
        counts.push_back(rg.count);
      }
      merged_end = rg.first + rg.count;
    }
    gl.BindVertexArray(vao_static);
    if (!firsts.empty())
      gl.MultiDrawElements(GL_TRIANGLES, counts.data(), GL_UNSIGNED_INT, firsts.data(),
                           static_cast<GLsizei>(firsts.size()));
    // pedestrians: visible ones into the instance buffer, cylinders then spheres
    inst_scratch.clear();
    for (const PedEntry& e : peds)
      if (visible(e.c, e.r)) inst_scratch.insert(inst_scratch.end(), e.cyl.begin(), e.cyl.end());
    n_cyl_inst = static_cast<int>(inst_scratch.size());
    for (const PedEntry& e : peds)
      if (visible(e.c, e.r)) inst_scratch.insert(inst_scratch.end(), e.sph.begin(), e.sph.end());
    n_sph_inst = static_cast<int>(inst_scratch.size()) - n_cyl_inst;
    if (!inst_scratch.empty()) {
      gl.BindVertexArray(vao_ped);
      gl.BindBuffer(GL_ARRAY_BUFFER, vbo_inst);
      gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(inst_scratch.size() * sizeof(PartInst)),
                    inst_scratch.data(), GL_STREAM_DRAW);
      if (n_cyl_inst > 0) {
        SetInstancePointers(0);
        gl.DrawElementsInstanced(GL_TRIANGLES, cyl_count, GL_UNSIGNED_INT, Offset(0), n_cyl_inst);
      }
      if (n_sph_inst > 0) {
        SetInstancePointers(static_cast<size_t>(n_cyl_inst));
        gl.DrawElementsInstanced(GL_TRIANGLES, sph_count, GL_UNSIGNED_INT,
                                 Offset(static_cast<size_t>(cyl_count) * sizeof(uint32_t)), n_sph_inst);
      }
    }
    gl.BindVertexArray(0);
  }
};

Renderer::Renderer(const WorldConfig& world, int width, int height, int threads, double near_m,
                   double far_m)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    throw std::invalid_argument("renderer: image size must be in [1, 8192], got " +
                                std::to_string(width) + "x" + std::to_string(height));
  if (!(near_m > 0.0 && far_m > near_m))
    throw std::invalid_argument("renderer: need 0 < near_m < far_m");
  // llvmpipe reads LP_NUM_THREADS when the first context is created (process-wide)
  if (threads >= 0 && std::getenv("LP_NUM_THREADS") == nullptr)
    setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 0);
  Impl& m = *impl_;
  m.near_m = near_m;
  m.far_m = far_m;
  m.light_dir = world.light_direction.norm() > 1e-9 ? world.light_direction.normalized()
                                                     : Eigen::Vector3d(0, 0, -1);
  m.sky = world.sky_color;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  m.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (m.ctx == nullptr)
    throw std::runtime_error("renderer: OSMesaCreateContextAttribs (GL 3.3 core) failed");
  m.dummy.assign(16, 0u);
  m.MakeCurrent();
  m.gl.Load();
  Gl& gl = m.gl;

  const std::string common = kCommonVs;
  m.prog_depth = Link(gl, common + kDepthVs, kDepthFs);
  m.prog_color = Link(gl, common + kColorVs, kColorFs);
  m.depth_mvp = gl.GetUniformLocation(m.prog_depth, "u_mvp");
  m.depth_row = gl.GetUniformLocation(m.prog_depth, "u_depth_row");
  m.color_mvp = gl.GetUniformLocation(m.prog_color, "u_mvp");
  m.color_row = gl.GetUniformLocation(m.prog_color, "u_depth_row");
  m.color_light = gl.GetUniformLocation(m.prog_color, "u_light");

  // static scene, indexed range by range
  std::vector<Vtx> soup, verts;
  std::vector<uint32_t> idx;
  BuildStatic(world, &soup, &m.ranges);
  m.static_triangles = static_cast<int>(soup.size() / 3);
  for (Range& rg : m.ranges) {
    const size_t first = AppendIndexed(soup, static_cast<size_t>(rg.first),
                                       static_cast<size_t>(rg.count), &verts, &idx);
    rg.first = static_cast<GLint>(first);
  }
  gl.GenVertexArrays(1, &m.vao_static);
  gl.BindVertexArray(m.vao_static);
  gl.GenBuffers(1, &m.vbo_static);
  gl.BindBuffer(GL_ARRAY_BUFFER, m.vbo_static);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(Vtx)),
                verts.empty() ? nullptr : verts.data(), GL_STATIC_DRAW);
  gl.GenBuffers(1, &m.ebo_static);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo_static);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(uint32_t)),
                idx.empty() ? nullptr : idx.data(), GL_STATIC_DRAW);
  const GLsizei st = sizeof(Vtx);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, st, Offset(offsetof(Vtx, p)));
  gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, st, Offset(offsetof(Vtx, n)));
  gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, st, Offset(offsetof(Vtx, c)));
  gl.VertexAttribIPointer(3, 1, GL_INT, st, Offset(offsetof(Vtx, inst)));
  gl.VertexAttribIPointer(4, 1, GL_INT, st, Offset(offsetof(Vtx, tex)));
  for (GLuint i = 0; i < 5; ++i) gl.EnableVertexAttribArray(i);

  // pedestrian unit meshes and the per-part instance buffer
  std::vector<UnitVtx> unit_soup, unit;
  std::vector<uint32_t> unit_idx;
  int cyl_verts = 0, sph_verts = 0;
  BuildUnitMeshes(&unit_soup, &cyl_verts, &sph_verts);
  AppendIndexed(unit_soup, 0, static_cast<size_t>(cyl_verts), &unit, &unit_idx);
  AppendIndexed(unit_soup, static_cast<size_t>(cyl_verts), static_cast<size_t>(sph_verts), &unit,
                &unit_idx);
  m.cyl_count = cyl_verts;  // one index per soup vertex
  m.sph_count = sph_verts;
  gl.GenVertexArrays(1, &m.vao_ped);
  gl.BindVertexArray(m.vao_ped);
  gl.GenBuffers(1, &m.vbo_unit);
  gl.BindBuffer(GL_ARRAY_BUFFER, m.vbo_unit);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(unit.size() * sizeof(UnitVtx)),
                unit.data(), GL_STATIC_DRAW);
  gl.GenBuffers(1, &m.ebo_unit);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo_unit);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(unit_idx.size() * sizeof(uint32_t)),
                unit_idx.data(), GL_STATIC_DRAW);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(UnitVtx), Offset(offsetof(UnitVtx, p)));
  gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(UnitVtx), Offset(offsetof(UnitVtx, n)));
  gl.GenBuffers(1, &m.vbo_inst);
  m.SetInstancePointers(0);
  for (GLuint i = 0; i < 9; ++i) gl.EnableVertexAttribArray(i);
  for (GLuint i = 2; i < 9; ++i) gl.VertexAttribDivisor(i, 1);
  gl.BindVertexArray(0);

  // framebuffers: (R32F depth, R32I id, 24-bit z) and (RGBA8, 24-bit z)
  auto rb = [&](GLenum fmt) {
    GLuint id = 0;
    gl.GenRenderbuffers(1, &id);
    gl.BindRenderbuffer(GL_RENDERBUFFER, id);
    gl.RenderbufferStorage(GL_RENDERBUFFER, fmt, width, height);
    return id;
  };
  m.rb_depth_f = rb(GL_R32F);
  m.rb_inst = rb(GL_R32I);
  m.rb_zbuf = rb(GL_DEPTH_COMPONENT24);
  m.rb_rgba = rb(GL_RGBA8);
  gl.GenFramebuffers(1, &m.fbo_depth);
  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo_depth);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.rb_depth_f);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, m.rb_inst);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.rb_zbuf);
  const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  gl.DrawBuffers(2, bufs);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("renderer: depth/id framebuffer incomplete");
  gl.GenFramebuffers(1, &m.fbo_color);
  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo_color);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.rb_rgba);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.rb_zbuf);
  gl.DrawBuffers(1, bufs);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("renderer: colour framebuffer incomplete");

  gl.Viewport(0, 0, width, height);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.Enable(GL_CULL_FACE);
  gl.CullFace(GL_BACK);
  gl.FrontFace(GL_CW);  // the flipped rows mirror the winding
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  if (gl.GetError() != GL_NO_ERROR) throw std::runtime_error("renderer: GL error during setup");
}

Renderer::~Renderer() {
  Impl& m = *impl_;
  if (m.ctx == nullptr) return;
  if (OSMesaMakeCurrent(m.ctx, m.dummy.data(), GL_UNSIGNED_BYTE, 4, 4) && m.gl.DeleteBuffers) {
    Gl& gl = m.gl;
    gl.DeleteFramebuffers(1, &m.fbo_depth);
    gl.DeleteFramebuffers(1, &m.fbo_color);
    const GLuint rbs[4] = {m.rb_depth_f, m.rb_inst, m.rb_zbuf, m.rb_rgba};
    gl.DeleteRenderbuffers(4, rbs);
    const GLuint bufs[5] = {m.vbo_static, m.ebo_static, m.vbo_unit, m.ebo_unit, m.vbo_inst};
    gl.DeleteBuffers(5, bufs);
    const GLuint vaos[2] = {m.vao_static, m.vao_ped};
    gl.DeleteVertexArrays(2, vaos);
    gl.DeleteProgram(m.prog_depth);
    gl.DeleteProgram(m.prog_color);
  }
  OSMesaDestroyContext(m.ctx);
}

int Renderer::StaticTriangles() const { return impl_->static_triangles; }

void Renderer::SetPedestrians(const std::vector<PedestrianState>& peds) {
  Impl& m = *impl_;
  auto fill = [](const BodyPart& p, const Eigen::Vector3d& col, int inst, PartInst* out) {
    for (int i = 0; i < 3; ++i) {
      out->o[i] = static_cast<float>(p.M_WU.translation()[i]);
      out->mx[i] = static_cast<float>(p.M_WU.linear()(i, 0));
      out->my[i] = static_cast<float>(p.M_WU.linear()(i, 1));
      out->mz[i] = static_cast<float>(p.M_WU.linear()(i, 2));
      out->c[i] = static_cast<float>(col[i]);
    }
    out->inst = inst;
    out->tex = kPedestrianTexture;
  };
  m.peds.resize(peds.size());  // entries keep their capacity across frames
  const Eigen::Vector3d skin(0.85, 0.65, 0.5);
  for (size_t k = 0; k < peds.size(); ++k) {
    const PedestrianState& ped = peds[k];
    Impl::PedEntry& e = m.peds[k];
    e.c = Eigen::Vector3d(ped.p_W.x(), ped.p_W.y(), 0.5 * ped.height_m);
    e.r = std::hypot(ped.radius_m, 0.5 * ped.height_m) + 0.05;
    e.cyl.clear();
    e.sph.clear();
    const Eigen::Vector3d col = PedColor(ped.id);
    const int inst = PedestrianInstance(ped.id);
    for (const auto& p : PedestrianParts(ped)) {
      PartInst pi{};
      if (p.shape == BodyPart::Shape::kCylinder) {
        fill(p, col, inst, &pi);
        e.cyl.push_back(pi);
      } else {
        fill(p, skin, inst, &pi);
        e.sph.push_back(pi);
      }
    }
  }
}

void Renderer::RenderDepthId(const Eigen::Isometry3d& T_WC, const core::CameraIntrinsics& K,
                             DepthIdFrame* out, double cull_depth_m) {
  RenderDepthPass(T_WC, K, true, cull_depth_m, out);
}

void Renderer::RenderDepth(const Eigen::Isometry3d& T_WC, const core::CameraIntrinsics& K,
                           DepthIdFrame* out, double cull_depth_m) {
  RenderDepthPass(T_WC, K, false, cull_depth_m, out);
}

double Renderer::PedestrianBoundRadius() const {
  double r = 0.0;
  for (const Impl::PedEntry& e : impl_->peds) r = std::max(r, e.r);
  return r;
}

void Renderer::RenderDepthPass(const Eigen::Isometry3d& T_WC, const core::CameraIntrinsics& K,
                               bool with_instance, double cull_depth_m, DepthIdFrame* out) {
  if (!(cull_depth_m > 0.0))
    throw std::invalid_argument("renderer: cull_depth_m must be > 0 (infinity: none), got " +
                                std::to_string(cull_depth_m));
  if (K.width != width_ || K.height != height_)
    throw std::invalid_argument("renderer: intrinsics size differs from the renderer's");
  Impl& m = *impl_;
  Gl& gl = m.gl;
  m.MakeCurrent();
  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo_depth);
  // the id target is written only when asked for (the FBO keeps the setting)
  if (m.id_target_on != with_instance) {
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0,
                            with_instance ? GLenum{GL_COLOR_ATTACHMENT1} : GLenum{GL_NONE}};
    gl.DrawBuffers(2, bufs);
    m.id_target_on = with_instance;
  }
  gl.Viewport(0, 0, width_, height_);
  const GLfloat zero[4] = {0.f, 0.f, 0.f, 0.f};
  const GLint none[4] = {kInstanceNone, 0, 0, 0};
  const GLfloat one = 1.f;
  gl.ClearBufferfv(GL_COLOR, 0, zero);
  if (with_instance) gl.ClearBufferiv(GL_COLOR, 1, none);
  gl.ClearBufferfv(GL_DEPTH, 0, &one);
  gl.UseProgram(m.prog_depth);
  m.DrawScene(m.depth_mvp, m.depth_row, T_WC, K, cull_depth_m);
  out->width = width_;
  out->height = height_;
  out->cull_depth_m = cull_depth_m;
  const size_t n = static_cast<size_t>(width_) * static_cast<size_t>(height_);
  out->depth_m.resize(n);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.ReadPixels(0, 0, width_, height_, GL_RED, GL_FLOAT, out->depth_m.data());
  if (!with_instance) {
    if (out->instance.size() == n) m.spare_instance.swap(out->instance);
    out->instance.clear();
    return;
  }
  // every pixel is read back: a buffer of the right size needs no zero-fill
  // (resize after clear would write 4 n bytes first)
  if (out->instance.size() != n && m.spare_instance.size() == n) out->instance.swap(m.spare_instance);
  out->instance.resize(n);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
  gl.ReadPixels(0, 0, width_, height_, GL_RED_INTEGER, GL_INT, out->instance.data());
}

void Renderer::RenderColor(const Eigen::Isometry3d& T_WC, const core::CameraIntrinsics& K,
                           std::vector<uint8_t>* rgb) {
  if (K.width != width_ || K.height != height_)
    throw std::invalid_argument("renderer: intrinsics size differs from the renderer's");
  Impl& m = *impl_;
  Gl& gl = m.gl;
  m.MakeCurrent();
  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo_color);
  gl.Viewport(0, 0, width_, height_);
  const GLfloat sky[4] = {static_cast<float>(m.sky.x()), static_cast<float>(m.sky.y()),
                          static_cast<float>(m.sky.z()), 1.f};
  const GLfloat one = 1.f;
  gl.ClearBufferfv(GL_COLOR, 0, sky);
  gl.ClearBufferfv(GL_DEPTH, 0, &one);
  gl.UseProgram(m.prog_color);
  gl.Uniform3f(m.color_light, static_cast<float>(m.light_dir.x()),
               static_cast<float>(m.light_dir.y()), static_cast<float>(m.light_dir.z()));
  m.DrawScene(m.color_mvp, m.color_row, T_WC, K);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  rgb->resize(static_cast<size_t>(width_) * height_ * 3);
  gl.ReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, rgb->data());
}

}  // namespace asaa::sim
