#include "sim/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/units.hpp"
#include "sim/render/gl_functions.hpp"
#include "sim/render/scene_meshes.hpp"
#include "sim/render/shaders.hpp"

namespace asaa::sim {

namespace {

using ::asaa::core::kPi;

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

// depth culling's margin beyond DepthIdFrame::cull_depth_m: above the z-buffer's
// resolution (depth^2 / (near 2^24): 1.1 mm at 30 m with near 0.05 m) and the
// float error of the depth written, at the depths the sensors cull at (m)
constexpr double kCullSlack = 0.05;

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
  std::vector<MeshRange> ranges;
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
    for (const MeshRange& rg : ranges) {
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

  // the OSMesa context (GL 3.3 core, no default depth or stencil), made
  // current, and the GL entry points
  void CreateContext() {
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
    ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (ctx == nullptr)
      throw std::runtime_error("renderer: OSMesaCreateContextAttribs (GL 3.3 core) failed");
    dummy.assign(16, 0u);
    MakeCurrent();
    gl.Load();
  }

  // the depth and colour programs and their uniforms
  void LinkPrograms() {
    prog_depth = LinkDepthProgram(gl);
    prog_color = LinkColorProgram(gl);
    depth_mvp = gl.GetUniformLocation(prog_depth, "u_mvp");
    depth_row = gl.GetUniformLocation(prog_depth, "u_depth_row");
    color_mvp = gl.GetUniformLocation(prog_color, "u_mvp");
    color_row = gl.GetUniformLocation(prog_color, "u_depth_row");
    color_light = gl.GetUniformLocation(prog_color, "u_light");
  }

  // the static scene, indexed range by range, in vao_static
  void UploadStaticScene(const WorldConfig& world) {
    std::vector<StaticVertex> soup, verts;
    std::vector<uint32_t> idx;
    BuildStaticScene(world, &soup, &ranges);
    static_triangles = static_cast<int>(soup.size() / 3);
    for (MeshRange& rg : ranges) {
      const size_t first = AppendIndexed(soup, static_cast<size_t>(rg.first),
                                         static_cast<size_t>(rg.count), &verts, &idx);
      rg.first = static_cast<int32_t>(first);
    }
    gl.GenVertexArrays(1, &vao_static);
    gl.BindVertexArray(vao_static);
    gl.GenBuffers(1, &vbo_static);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_static);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(StaticVertex)),
                  verts.empty() ? nullptr : verts.data(), GL_STATIC_DRAW);
    gl.GenBuffers(1, &ebo_static);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_static);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(uint32_t)),
                  idx.empty() ? nullptr : idx.data(), GL_STATIC_DRAW);
    const GLsizei st = sizeof(StaticVertex);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, st, Offset(offsetof(StaticVertex, p)));
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, st, Offset(offsetof(StaticVertex, n)));
    gl.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, st, Offset(offsetof(StaticVertex, c)));
    gl.VertexAttribIPointer(3, 1, GL_INT, st, Offset(offsetof(StaticVertex, inst)));
    gl.VertexAttribIPointer(4, 1, GL_INT, st, Offset(offsetof(StaticVertex, tex)));
    for (GLuint i = 0; i < 5; ++i) gl.EnableVertexAttribArray(i);
  }

  // the pedestrian unit meshes and the per-part instance buffer, in vao_ped
  void UploadPedestrianMeshes() {
    std::vector<UnitVertex> unit_soup, unit;
    std::vector<uint32_t> unit_idx;
    int cyl_verts = 0, sph_verts = 0;
    BuildUnitMeshes(&unit_soup, &cyl_verts, &sph_verts);
    AppendIndexed(unit_soup, 0, static_cast<size_t>(cyl_verts), &unit, &unit_idx);
    AppendIndexed(unit_soup, static_cast<size_t>(cyl_verts), static_cast<size_t>(sph_verts), &unit,
                  &unit_idx);
    cyl_count = cyl_verts;  // one index per soup vertex
    sph_count = sph_verts;
    gl.GenVertexArrays(1, &vao_ped);
    gl.BindVertexArray(vao_ped);
    gl.GenBuffers(1, &vbo_unit);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo_unit);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(unit.size() * sizeof(UnitVertex)),
                  unit.data(), GL_STATIC_DRAW);
    gl.GenBuffers(1, &ebo_unit);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_unit);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(unit_idx.size() * sizeof(uint32_t)),
                  unit_idx.data(), GL_STATIC_DRAW);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(UnitVertex), Offset(offsetof(UnitVertex, p)));
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(UnitVertex), Offset(offsetof(UnitVertex, n)));
    gl.GenBuffers(1, &vbo_inst);
    SetInstancePointers(0);
    for (GLuint i = 0; i < 9; ++i) gl.EnableVertexAttribArray(i);
    for (GLuint i = 2; i < 9; ++i) gl.VertexAttribDivisor(i, 1);
    gl.BindVertexArray(0);
  }

  // the framebuffers: (R32F depth, R32I id, 24-bit z) and (RGBA8, 24-bit z)
  void CreateFramebuffers(int width, int height) {
    auto rb = [&](GLenum fmt) {
      GLuint id = 0;
      gl.GenRenderbuffers(1, &id);
      gl.BindRenderbuffer(GL_RENDERBUFFER, id);
      gl.RenderbufferStorage(GL_RENDERBUFFER, fmt, width, height);
      return id;
    };
    rb_depth_f = rb(GL_R32F);
    rb_inst = rb(GL_R32I);
    rb_zbuf = rb(GL_DEPTH_COMPONENT24);
    rb_rgba = rb(GL_RGBA8);
    gl.GenFramebuffers(1, &fbo_depth);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_depth);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_depth_f);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, rb_inst);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_zbuf);
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    gl.DrawBuffers(2, bufs);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("renderer: depth/id framebuffer incomplete");
    gl.GenFramebuffers(1, &fbo_color);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_color);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_rgba);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_zbuf);
    gl.DrawBuffers(1, bufs);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("renderer: colour framebuffer incomplete");
  }

  // viewport, depth test, back-face culling, pixel packing
  void SetFixedState(int width, int height) {
    gl.Viewport(0, 0, width, height);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.Enable(GL_CULL_FACE);
    gl.CullFace(GL_BACK);
    gl.FrontFace(GL_CW);  // the flipped rows mirror the winding
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    if (gl.GetError() != GL_NO_ERROR) throw std::runtime_error("renderer: GL error during setup");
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
  // context, programs, meshes, render targets, then the fixed GL state
  m.CreateContext();
  m.LinkPrograms();
  m.UploadStaticScene(world);
  m.UploadPedestrianMeshes();
  m.CreateFramebuffers(width, height);
  m.SetFixedState(width, height);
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
