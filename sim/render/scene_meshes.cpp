#include "sim/render/scene_meshes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <type_traits>

#include <Eigen/Geometry>

#include "core/units.hpp"
#include "sim/render/renderer.hpp"

namespace asaa::sim {

namespace {

using ::asaa::core::kPi;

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

StaticVertex MakeVtx(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& c,
                     int inst, int tex) {
  StaticVertex v{};
  for (int i = 0; i < 3; ++i) {
    v.p[i] = static_cast<float>(p[i]);
    v.n[i] = static_cast<float>(n[i]);
    v.c[i] = static_cast<float>(c[i]);
  }
  v.inst = inst;
  v.tex = tex;
  return v;
}

UnitVertex MakeUnit(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  UnitVertex v{};
  for (int i = 0; i < 3; ++i) {
    v.p[i] = static_cast<float>(p[i]);
    v.n[i] = static_cast<float>(n[i]);
  }
  return v;
}

void AddQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d, const Eigen::Vector3d& n, const Eigen::Vector3d& col,
             int inst, int tex, std::vector<StaticVertex>* out) {
  AddTri(MakeVtx(a, n, col, inst, tex), MakeVtx(b, n, col, inst, tex),
         MakeVtx(c, n, col, inst, tex), n, out);
  AddTri(MakeVtx(a, n, col, inst, tex), MakeVtx(c, n, col, inst, tex),
         MakeVtx(d, n, col, inst, tex), n, out);
}

// unique vertices by their bytes, in order of first use
template <typename V>
size_t AppendIndexedSoup(const std::vector<V>& soup, size_t first, size_t count, std::vector<V>* verts,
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

void CloseRange(const std::vector<StaticVertex>& v, size_t first, std::vector<MeshRange>* ranges) {
  if (v.size() == first) return;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (size_t i = first; i < v.size(); ++i) {
    const Eigen::Vector3d p(v[i].p[0], v[i].p[1], v[i].p[2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  MeshRange r;
  r.first = static_cast<int32_t>(first);
  r.count = static_cast<int32_t>(v.size() - first);
  r.c = 0.5 * (lo + hi);
  r.r = 0.5 * (hi - lo).norm() + 1e-3;
  ranges->push_back(r);
}

}  // namespace

// polygon radius whose deviation from the true circle is symmetric (+-)
double SymmetricRadius(double r, int segments) {
  return 2.0 * r / (1.0 + std::cos(kPi / segments));
}

int CylinderSegments(double radius_m) {
  // segments so that the polygon deviates at most ~0.25 mm from the circle
  const double tol = 0.00025;
  const int n = static_cast<int>(std::ceil(kPi / std::acos(std::max(-1.0, 1.0 - 2.0 * tol / radius_m))));
  return std::clamp(n, 12, 128);
}

void BuildStaticScene(const WorldConfig& world, std::vector<StaticVertex>* out, std::vector<MeshRange>* ranges) {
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
    const double yaw = core::DegToRad(o.yaw_deg);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (o.type == ObjectType::kBox) {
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
      const int n = CylinderSegments(o.radius);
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

void BuildUnitMeshes(std::vector<UnitVertex>* out, int* cyl_count, int* sph_count) {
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

size_t AppendIndexed(const std::vector<StaticVertex>& soup, size_t first, size_t count,
                     std::vector<StaticVertex>* verts, std::vector<uint32_t>* idx) {
  return AppendIndexedSoup(soup, first, count, verts, idx);
}

size_t AppendIndexed(const std::vector<UnitVertex>& soup, size_t first, size_t count,
                     std::vector<UnitVertex>* verts, std::vector<uint32_t>* idx) {
  return AppendIndexedSoup(soup, first, count, verts, idx);
}

}  // namespace asaa::sim
