// sim/render/scene_meshes: the renderer's CPU meshes against closed forms,
// without GL: triangle and vertex counts, unit normals, indices in range,
// closed surfaces wound outward and enclosed volumes.

#include "sim/render/scene_meshes.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/units.hpp"
#include "sim/render/renderer.hpp"

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;

template <typename V>
Eigen::Vector3d P(const V& v) {
  return {v.p[0], v.p[1], v.p[2]};
}
template <typename V>
Eigen::Vector3d N(const V& v) {
  return {v.n[0], v.n[1], v.n[2]};
}

// a world without ground (empty bounds) holding `objects`
WorldConfig ObjectsOnly(const std::vector<ObjectConfig>& objects) {
  WorldConfig w;
  w.bounds.min = Eigen::Vector2d::Zero();
  w.bounds.max = Eigen::Vector2d::Zero();
  w.objects = objects;
  return w;
}

ObjectConfig Box(const Eigen::Vector3d& position, const Eigen::Vector3d& size, double yaw_deg) {
  ObjectConfig o;
  o.type = ObjectType::kBox;
  o.position = position;
  o.size = size;
  o.yaw_deg = yaw_deg;
  return o;
}

ObjectConfig Cylinder(const Eigen::Vector3d& position, double radius, double height, double yaw_deg) {
  ObjectConfig o;
  o.type = ObjectType::kCylinder;
  o.position = position;
  o.radius = radius;
  o.height = height;
  o.yaw_deg = yaw_deg;
  return o;
}

// the closed-surface properties of the triangle list soup[first, first + count):
// vertices within 1e-6 m taken as one, every directed edge used once and its
// reverse once (closed, consistently wound), each triangle's normal within
// 90 deg of its vertices' normals; returns the enclosed signed volume (m^3,
// positive when wound counter-clockwise seen from outside)
template <typename V>
double CheckClosed(const std::vector<V>& soup, size_t first, size_t count) {
  EXPECT_EQ(count % 3, 0u);
  std::vector<Eigen::Vector3d> welded;
  auto id = [&welded](const Eigen::Vector3d& p) {
    for (size_t k = 0; k < welded.size(); ++k)
      if ((welded[k] - p).norm() < 1e-6) return static_cast<int>(k);
    welded.push_back(p);
    return static_cast<int>(welded.size() - 1);
  };
  std::map<std::pair<int, int>, int> edges;
  double volume = 0.0;
  const Eigen::Vector3d o = count > 0 ? P(soup[first]) : Eigen::Vector3d::Zero();  // for the volume
  for (size_t t = first; t < first + count; t += 3) {
    const Eigen::Vector3d a = P(soup[t]), b = P(soup[t + 1]), c = P(soup[t + 2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    EXPECT_GT(n.norm(), 0.0) << "degenerate triangle " << t / 3;
    for (int k = 0; k < 3; ++k) EXPECT_GT(n.dot(N(soup[t + k])), 0.0) << "triangle " << t / 3 << " vertex " << k;
    const int ia = id(a), ib = id(b), ic = id(c);
    ++edges[{ia, ib}];
    ++edges[{ib, ic}];
    ++edges[{ic, ia}];
    volume += (a - o).dot((b - o).cross(c - o)) / 6.0;
  }
  for (const auto& edge : edges) {
    const std::pair<int, int>& e = edge.first;
    EXPECT_EQ(edge.second, 1) << "edge " << e.first << "-" << e.second << " used " << edge.second << " times";
    const auto rev = edges.find({e.second, e.first});
    EXPECT_TRUE(rev != edges.end() && rev->second == 1) << "edge " << e.first << "-" << e.second << " open";
  }
  return volume;
}

template <typename V>
void ExpectUnitNormals(const std::vector<V>& soup) {
  for (size_t i = 0; i < soup.size(); ++i) EXPECT_NEAR(N(soup[i]).norm(), 1.0, 1e-6) << "vertex " << i;
}

// indexing: indices in range, the same vertices (bytewise) in the same order;
// expect_unique distinct vertices (0: any number)
template <typename V>
void ExpectIndexedSame(const std::vector<V>& soup, size_t first, size_t count, size_t expect_unique) {
  std::vector<V> verts;
  std::vector<uint32_t> idx(5, 0);  // a start past existing indices
  const size_t start = AppendIndexed(soup, first, count, &verts, &idx);
  EXPECT_EQ(start, 5u);
  ASSERT_EQ(idx.size(), 5 + count);
  if (expect_unique > 0) {
    EXPECT_EQ(verts.size(), expect_unique);
  }
  EXPECT_LE(verts.size(), count);
  for (size_t i = 0; i < count; ++i) {
    ASSERT_LT(idx[start + i], verts.size());
    EXPECT_EQ(std::memcmp(&verts[idx[start + i]], &soup[first + i], sizeof(V)), 0) << "index " << i;
  }
}

TEST(SceneMeshesTest, BoxHasTwelveTrianglesClosedOutwardWithItsVolume) {
  const Eigen::Vector3d size(1.0, 2.0, 3.0), centre(1.0, 2.0, 1.5);
  std::vector<StaticVertex> soup;
  std::vector<MeshRange> ranges;
  BuildStaticScene(ObjectsOnly({Box(centre, size, 30.0)}), &soup, &ranges);
  ASSERT_EQ(soup.size(), 36u);
  ASSERT_EQ(ranges.size(), 1u);
  EXPECT_EQ(ranges[0].first, 0);
  EXPECT_EQ(ranges[0].count, 36);
  ExpectUnitNormals(soup);
  EXPECT_NEAR(CheckClosed(soup, 0, soup.size()), size.prod(), 1e-5);
  // inside the rotated box, inside the range's bounding sphere, instance of object 0
  const Eigen::Matrix3d R = Eigen::AngleAxisd(core::DegToRad(30.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const StaticVertex& v : soup) {
    const Eigen::Vector3d local = R.transpose() * (P(v) - centre);
    EXPECT_TRUE((local.cwiseAbs() - 0.5 * size).maxCoeff() < 1e-5);
    EXPECT_LE((P(v) - ranges[0].c).norm(), ranges[0].r);
    EXPECT_EQ(v.inst, StaticInstance(0));
  }
  // a face's 4 corners share its normal: 24 distinct vertices
  ExpectIndexedSame(soup, 0, soup.size(), 24);
}

TEST(SceneMeshesTest, CylinderHasFourTrianglesASegmentClosedOutwardWithThePolygonsVolume) {
  for (const double radius : {0.05, 0.3, 2.0}) {
    const double height = 1.7;
    std::vector<StaticVertex> soup;
    std::vector<MeshRange> ranges;
    BuildStaticScene(ObjectsOnly({Cylinder({-1.0, 0.5, 2.0}, radius, height, 10.0)}), &soup, &ranges);
    const int n = CylinderSegments(radius);
    ASSERT_EQ(soup.size(), 12u * static_cast<size_t>(n)) << "radius " << radius;
    ASSERT_EQ(ranges.size(), 1u);
    ExpectUnitNormals(soup);
    // the prism on the regular n-gon of radius rv
    const double rv = SymmetricRadius(radius, n);
    const double volume = 0.5 * n * rv * rv * std::sin(2.0 * kPi / n) * height;
    EXPECT_NEAR(CheckClosed(soup, 0, soup.size()), volume, 1e-4 * volume) << "radius " << radius;
    for (const StaticVertex& v : soup) EXPECT_LE((P(v) - ranges[0].c).norm(), ranges[0].r);
    ExpectIndexedSame(soup, 0, soup.size(), 0);
  }
}

TEST(SceneMeshesTest, CylinderSegmentsKeepThePolygonWithinAQuarterMillimetre) {
  for (const double radius : {0.01, 0.1, 0.3, 1.0, 3.0, 20.0}) {
    const int n = CylinderSegments(radius);
    EXPECT_GE(n, 12);
    EXPECT_LE(n, 128);
    // the symmetric polygon's vertices lie out by rv - r, its edge midpoints in by r - rv cos(pi / n)
    const double rv = SymmetricRadius(radius, n);
    const double out = rv - radius, in = radius - rv * std::cos(kPi / n);
    EXPECT_NEAR(out, in, 1e-12);
    if (n < 128) {
      EXPECT_LE(out, 0.00025 + 1e-12) << "radius " << radius;
    }
  }
}

TEST(SceneMeshesTest, GroundTilesOfAtMostFourMetresCoverTheBoundsFacingUp) {
  WorldConfig w = ObjectsOnly({});
  w.bounds.min = Eigen::Vector2d(-5.0, 1.0);
  w.bounds.max = Eigen::Vector2d(5.0, 7.0);
  std::vector<StaticVertex> soup;
  std::vector<MeshRange> ranges;
  BuildStaticScene(w, &soup, &ranges);
  ASSERT_EQ(ranges.size(), 6u);  // ceil(10 / 4) x ceil(6 / 4)
  ASSERT_EQ(soup.size(), 36u);
  double area = 0.0;
  for (size_t t = 0; t < soup.size(); t += 3) {
    const Eigen::Vector3d n = (P(soup[t + 1]) - P(soup[t])).cross(P(soup[t + 2]) - P(soup[t]));
    EXPECT_GT(n.z(), 0.0);
    area += 0.5 * n.norm();
  }
  EXPECT_NEAR(area, 60.0, 1e-5);
  for (const MeshRange& r : ranges) {
    EXPECT_EQ(r.count, 6);
    for (int i = r.first; i < r.first + r.count; ++i) {
      EXPECT_EQ(soup[static_cast<size_t>(i)].inst, kInstanceGround);
      EXPECT_EQ(soup[static_cast<size_t>(i)].tex, kGroundTexture);
      EXPECT_LE((P(soup[static_cast<size_t>(i)]) - r.c).norm(), r.r);
    }
  }
}

TEST(SceneMeshesTest, RangesFollowEachOtherAfterTheGround) {
  WorldConfig w = ObjectsOnly({Box({0, 0, 0.5}, {1, 1, 1}, 0.0), Cylinder({3, 0, 1}, 0.4, 2.0, 0.0)});
  w.bounds.min = Eigen::Vector2d(-2.0, -2.0);
  w.bounds.max = Eigen::Vector2d(2.0, 2.0);
  std::vector<StaticVertex> soup;
  std::vector<MeshRange> ranges;
  BuildStaticScene(w, &soup, &ranges);
  ASSERT_EQ(ranges.size(), 3u);  // one tile, the box, the cylinder
  int next = 0;
  for (const MeshRange& r : ranges) {
    EXPECT_EQ(r.first, next);
    next += r.count;
  }
  EXPECT_EQ(static_cast<size_t>(next), soup.size());
  EXPECT_EQ(soup[static_cast<size_t>(ranges[2].first)].inst, StaticInstance(1));
}

TEST(SceneMeshesTest, UnitCylinderAndSphereAreClosedOutwardWithTheirVolumes) {
  std::vector<UnitVertex> soup;
  int cyl = 0, sph = 0;
  BuildUnitMeshes(&soup, &cyl, &sph);
  const int n = kPedCylinderSegments, rings = kPedSphereRings, sectors = kPedSphereSectors;
  ASSERT_EQ(cyl, 12 * n);
  ASSERT_EQ(sph, 3 * (2 * rings * sectors - 2 * sectors));  // one triangle a sector at each pole
  ASSERT_EQ(soup.size(), static_cast<size_t>(cyl + sph));
  ExpectUnitNormals(soup);
  // cylinder: radius 1, z in [0, 1], the n-gon prism
  const double rv = SymmetricRadius(1.0, n);
  EXPECT_NEAR(CheckClosed(soup, 0, static_cast<size_t>(cyl)), 0.5 * n * rv * rv * std::sin(2.0 * kPi / n), 1e-6);
  for (int i = 0; i < cyl; ++i) {
    const Eigen::Vector3d p = P(soup[static_cast<size_t>(i)]);
    EXPECT_LE(p.head<2>().norm(), rv + 1e-6);
    EXPECT_GE(p.z(), -1e-6);
    EXPECT_LE(p.z(), 1.0 + 1e-6);
  }
  // sphere: vertices on the sphere of radius SymmetricRadius(1, sectors), a
  // volume below its ball's and above the unit ball's less the facets' cut
  const double rs = SymmetricRadius(1.0, sectors);
  const double v_sph = CheckClosed(soup, static_cast<size_t>(cyl), static_cast<size_t>(sph));
  EXPECT_LT(v_sph, 4.0 / 3.0 * kPi * rs * rs * rs);
  EXPECT_GT(v_sph, 0.8 * 4.0 / 3.0 * kPi);
  for (int i = cyl; i < cyl + sph; ++i) EXPECT_NEAR(P(soup[static_cast<size_t>(i)]).norm(), rs, 1e-6);
  ExpectIndexedSame(soup, 0, static_cast<size_t>(cyl), 0);
  ExpectIndexedSame(soup, static_cast<size_t>(cyl), static_cast<size_t>(sph), 0);
}

}  // namespace
}  // namespace asaa::sim
