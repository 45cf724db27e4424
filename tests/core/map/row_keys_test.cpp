// The row keys' two kernels (core/map/row_keys.hpp) against each other and
// against the definition: random rows with every kind of depth (none, NaN,
// inf, too close, beyond max range, on voxel boundaries, negative and large
// coordinates), odd widths for the scalar tail, and boxes over random column
// spans whose faces pass through the points.

#include "core/map/row_keys.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/map/end_voxels.hpp"
#include "core/map/voxel_window.hpp"

namespace asaa::core {
namespace {

struct Row {
  std::vector<float> depth;
  std::vector<double> col_x, col_y, col_z, col_a2, far;
  RowTerms terms{};
};

// a random row of width n: the camera anywhere in +-300 m, depths of every kind
Row RandomRow(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  Row r;
  const double res = uniform(0.05, 0.3);
  for (int u = 0; u < n; ++u) {
    const double a = uniform(-1.2, 1.2);
    r.col_x.push_back(a * uniform(-1.0, 1.0));
    r.col_y.push_back(a * uniform(-1.0, 1.0));
    r.col_z.push_back(a * uniform(-1.0, 1.0));
    r.col_a2.push_back(a * a);
    r.far.push_back(uniform(2.0, 6.0));
    const double k = unit(rng);
    float d;
    if (k < 0.05) d = 0.f;
    else if (k < 0.08) d = std::numeric_limits<float>::quiet_NaN();
    else if (k < 0.11) d = std::numeric_limits<float>::infinity();
    else if (k < 0.13) d = -std::numeric_limits<float>::infinity();
    else if (k < 0.15) d = static_cast<float>(-uniform(0.0, 3.0));
    else if (k < 0.20) d = static_cast<float>(uniform(0.0, 0.3));   // near min range
    else if (k < 0.30) d = static_cast<float>(uniform(5.0, 40.0));  // beyond max range
    else if (k < 0.35) d = static_cast<float>(std::round(uniform(0.5, 5.0) / res) * res);  // on a boundary
    else d = static_cast<float>(uniform(0.2, 6.0));
    r.depth.push_back(d);
  }
  const double scale = unit(rng) < 0.2 ? 300.0 : 3.0;
  r.terms = RowTerms{r.depth.data(), r.col_x.data(), r.col_y.data(), r.col_z.data(), r.col_a2.data(), r.far.data(),
                     uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale),
                     uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-1.0, 1.0), 1.0 + uniform(0.0, 1.0),
                     1.0 / res, 0.04, 25.0};
  return r;
}

// the key of pixel u by the definition (RowKeys' contract)
uint64_t DefinedKey(const RowTerms& t, int u) {
  const double dep = t.depth[u];
  if (!(dep > 0.0 && dep < std::numeric_limits<double>::infinity())) return kNoEndKey;
  const double r2 = dep * dep * (t.q + t.col_a2[u]);
  if (r2 < t.min_r2) return kNoEndKey;
  const bool hit = r2 <= t.max_r2;
  const double s = hit ? dep : t.far[u];
  const Eigen::Vector3i i(FloorToInt((t.px + s * (t.dx + t.col_x[u])) * t.inv_res),
                          FloorToInt((t.py + s * (t.dy + t.col_y[u])) * t.inv_res),
                          FloorToInt((t.pz + s * (t.dz + t.col_z[u])) * t.inv_res));
  return PackEndKey(i) | (hit ? kEndHitBit : 0);
}

TEST(RowKeys, BothKernelsGiveTheDefinedKeysBitForBit) {
  std::mt19937_64 rng(7);
  int hits = 0, far = 0, none = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 330);  // odd widths: the scalar tail
    const Row r = RandomRow(rng, n);
    std::vector<uint64_t> best(n), scalar(n);
    RowKeys(r.terms, n, best.data());
    RowKeys(r.terms, n, scalar.data(), RowKernel::kScalar);
    for (int u = 0; u < n; ++u) {
      const uint64_t want = DefinedKey(r.terms, u);
      ASSERT_EQ(best[u], want) << "trial " << trial << " pixel " << u << " depth " << r.depth[u];
      ASSERT_EQ(scalar[u], want) << "trial " << trial << " pixel " << u;
      if (want == kNoEndKey) ++none;
      else if (want & kEndHitBit) ++hits;
      else ++far;
    }
  }
  // every outcome is well represented
  EXPECT_GT(hits, 20000);
  EXPECT_GT(far, 5000);
  EXPECT_GT(none, 10000);
}

TEST(RowKeys, BothKernelsDropExactlyTheHitsInsideABox) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int dropped = 0, kept = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 330);
    const Row r = RandomRow(rng, n);
    const RowTerms& t = r.terms;
    std::vector<uint64_t> keys(n);
    RowKeys(t, n, keys.data(), RowKernel::kScalar);
    // a box around the points of a few hits (faces through some of them)
    int u0 = static_cast<int>(rng() % n), u1 = static_cast<int>(rng() % n);
    if (u0 > u1) std::swap(u0, u1);
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::numeric_limits<double>::infinity();
      hi[a] = -lo[a];
    }
    auto point = [&](int u, int a) {
      const double p[3] = {t.px, t.py, t.pz}, d[3] = {t.dx, t.dy, t.dz};
      const double* c[3] = {t.col_x, t.col_y, t.col_z};
      return p[a] + static_cast<double>(t.depth[u]) * (d[a] + c[a][u]);
    };
    for (int k = 0; k < 3; ++k) {
      const int u = u0 + static_cast<int>(rng() % (u1 - u0 + 1));
      if (keys[u] == kNoEndKey || !(keys[u] & kEndHitBit)) continue;
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], point(u, a));
        hi[a] = std::max(hi[a], point(u, a));
      }
    }
    if (unit(rng) < 0.5)
      for (int a = 0; a < 3; ++a) {
        lo[a] -= unit(rng);
        hi[a] += unit(rng);
      }
    std::vector<uint64_t> best = keys, scalar = keys;
    BoxOutHits(t, lo, hi, u0, u1, best.data());
    BoxOutHits(t, lo, hi, u0, u1, scalar.data(), RowKernel::kScalar);
    for (int u = 0; u < n; ++u) {
      bool inside = u >= u0 && u <= u1 && keys[u] != kNoEndKey && (keys[u] & kEndHitBit);
      for (int a = 0; a < 3 && inside; ++a) inside = lo[a] <= point(u, a) && point(u, a) <= hi[a];
      const uint64_t want = inside ? kNoEndKey : keys[u];
      ASSERT_EQ(best[u], want) << "trial " << trial << " pixel " << u;
      ASSERT_EQ(scalar[u], want) << "trial " << trial << " pixel " << u;
      if (u >= u0 && u <= u1 && keys[u] != kNoEndKey && (keys[u] & kEndHitBit)) (inside ? dropped : kept)++;
    }
  }
  EXPECT_GT(dropped, 1000);
  EXPECT_GT(kept, 1000);
}

}  // namespace
}  // namespace asaa::core
