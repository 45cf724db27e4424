#include "core/map/distance_field.hpp"

#include <algorithm>
#include <cstddef>

#include "core/map/cpu_dispatch.hpp"

namespace asaa::core {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// acc[i] = min over d in [d_lo, d_hi] of src[i + d * stride] + d^2, i in [0, len);
// three offsets a pass (the min of values that are never NaN nor -0 does not
// depend on the order)
ASAA_CLONE_AVX2 void MinPlusRows(const float* src, ptrdiff_t stride, int d_lo, int d_hi, int len, float* acc) {
  std::fill(acc, acc + len, kInf);
  int d = d_lo;
  for (; d + 2 <= d_hi; d += 3) {
    const float* p0 = src + d * stride;
    const float* p1 = p0 + stride;
    const float* p2 = p1 + stride;
    const float c0 = static_cast<float>(d * d), c1 = static_cast<float>((d + 1) * (d + 1)),
                c2 = static_cast<float>((d + 2) * (d + 2));
    for (int i = 0; i < len; ++i) acc[i] = std::min(std::min(acc[i], p0[i] + c0), std::min(p1[i] + c1, p2[i] + c2));
  }
  for (; d <= d_hi; ++d) {
    const float* p = src + d * stride;
    const float c = static_cast<float>(d * d);
    for (int i = 0; i < len; ++i) acc[i] = std::min(acc[i], p[i] + c);
  }
}

// one row segment of the z pass: out[z * slab + i] for z in [z_lo, z_hi], the
// squared distance along z (+inf at the truncation t2) from the voxel i of
// log-odds row base + off_z[z] to the nearest occupied one (above thr) in
// [zs, ze]; fbig beyond any distance; acc (len) scratch
ASAA_CLONE_AVX2 void ScanZ(const float* base, const int* off_z, int zs, int ze, int z_lo, int z_hi, int len,
                           float thr, float t2, float fbig, float* out_row, size_t slab, float* acc) {
  // forward: distance to the last occupied z
  std::fill(acc, acc + len, -fbig);
  for (int z = zs; z <= ze; ++z) {
    const float* p = base + off_z[z];
    const float zf = static_cast<float>(z);
    for (int i = 0; i < len; ++i) acc[i] = p[i] > thr ? zf : acc[i];
    if (z >= z_lo && z <= z_hi) {
      float* out = out_row + static_cast<size_t>(z) * slab;
      for (int i = 0; i < len; ++i) out[i] = zf - acc[i];
    }
  }
  // backward: the nearer of the two, squared, +inf at the truncation
  std::fill(acc, acc + len, fbig);
  for (int z = ze; z >= zs; --z) {
    const float* p = base + off_z[z];
    const float zf = static_cast<float>(z);
    for (int i = 0; i < len; ++i) acc[i] = p[i] > thr ? zf : acc[i];
    if (z >= z_lo && z <= z_hi) {
      float* out = out_row + static_cast<size_t>(z) * slab;
      for (int i = 0; i < len; ++i) {
        const float d = std::min(out[i], acc[i] - zf);
        const float d2 = d * d;
        out[i] = d2 < t2 ? d2 : kInf;
      }
    }
  }
}

VoxelBox Cube(const Eigen::Vector3i& c, int r) {
  VoxelBox b;
  b.lo = c - Eigen::Vector3i::Constant(r);
  b.hi = c + Eigen::Vector3i::Constant(r);
  return b;
}

}  // namespace

DistanceField::DistanceField(int size_log2, double truncation_vox) : log2_(size_log2), n_(1 << size_log2) {
  nb_ = n_ >> kBlockLog2;
  trunc2_vox_ = static_cast<float>(truncation_vox * truncation_vox);
  // reach: the largest offset (voxels) whose square is below the truncation
  reach_vox_ = 0;
  while (static_cast<float>((reach_vox_ + 1) * (reach_vox_ + 1)) < trunc2_vox_ && reach_vox_ < n_ - 1) ++reach_vox_;
  sq_.resize(static_cast<size_t>(2 * reach_vox_ + 1));
  for (int d = -reach_vox_; d <= reach_vox_; ++d) sq_[d + reach_vox_] = static_cast<float>(d * d);
  // per dy^2 + dz^2 below the truncation, the largest |dx| that stays below it
  reach_x_.assign(static_cast<size_t>(2 * reach_vox_ * reach_vox_ + 2 * reach_vox_ + 1), 0);
  for (size_t q = 0; q < reach_x_.size(); ++q)
    while (static_cast<float>(q + (reach_x_[q] + 1) * (reach_x_[q] + 1)) < trunc2_vox_ && reach_x_[q] < reach_vox_)
      ++reach_x_[q];
  edt2_.assign(size_t{1} << (3 * log2_), kInf);
  const size_t pitch = static_cast<size_t>(n_ + 2 * reach_vox_);
  pass_z_.assign(pitch * pitch * n_, kInf);
  pass_y_.assign(pitch * pitch * n_, kInf);
  const size_t blocks = size_t{1} << (3 * (log2_ - kBlockLog2));
  block_out_.assign(blocks, 0);
  block_y_.assign(blocks, 0);
  block_z_.assign(blocks, 0);
  row_acc_.assign(n_, 0.f);
  off_y_.assign(n_, 0);
  off_z_.assign(n_, 0);
}

void DistanceField::NoteChange(const Eigen::Vector3i& i, bool occupied) {
  if (all_dirty_) return;
  std::vector<Eigen::Vector3i>& list = occupied ? added_ : removed_;
  if (list.size() >= kMaxChanges) {
    MarkAllDirty();
    return;
  }
  list.push_back(i);
}

void DistanceField::NoteStale(const VoxelBox& b) {
  if (all_dirty_) return;
  if (stale_.size() >= kMaxChanges) {
    MarkAllDirty();
    return;
  }
  stale_.push_back(b);
}

void DistanceField::MarkAllDirty() {
  added_.clear();
  removed_.clear();
  stale_.clear();
  all_dirty_ = true;
}

void DistanceField::Clear() {
  std::fill(edt2_.begin(), edt2_.end(), kInf);
  added_.clear();
  removed_.clear();
  stale_.clear();
  all_dirty_ = false;
}

// the part of each entering slab within reach of an occupied voxel of the
// band next to it is recomputed
void DistanceField::NoteEntering(const VoxelWindow& w, const Eigen::Vector3i& shift, const OccupancyView& occ) {
  const Eigen::Vector3i new_hi = w.Hi();
  for (int a = 0; a < 3; ++a) {
    const int d = shift[a];
    if (d == 0) continue;
    VoxelBox enter;
    enter.lo = w.origin;
    enter.hi = new_hi;
    enter.lo[a] = d > 0 ? new_hi[a] - d + 1 : w.origin[a];
    enter.hi[a] = d > 0 ? new_hi[a] : w.origin[a] - d - 1;
    VoxelBox band = enter;
    band.lo[a] = d > 0 ? std::max(w.origin[a], enter.lo[a] - reach_vox_) : enter.hi[a] + 1;
    band.hi[a] = d > 0 ? enter.lo[a] - 1 : std::min(new_hi[a], enter.hi[a] + reach_vox_);
    if (band.Empty()) continue;
    for (int z = band.lo.z(); z <= band.hi.z(); ++z)
      for (int y = band.lo.y(); y <= band.hi.y(); ++y)
        for (int x = band.lo.x(); x <= band.hi.x(); ++x) {
          if (!occ.Occupied(w.Storage(x, y, z))) continue;
          VoxelBox b = Cube(Eigen::Vector3i(x, y, z), reach_vox_);
          b.lo = b.lo.cwiseMax(enter.lo);
          b.hi = b.hi.cwiseMin(enter.hi);
          if (!b.Empty()) NoteStale(b);
        }
  }
}

// mark the blocks (window-relative) holding any voxel of index box b
void DistanceField::MarkBox(const VoxelWindow& w, const VoxelBox& b) {
  const Eigen::Vector3i lo = b.lo.cwiseMax(w.origin) - w.origin;
  const Eigen::Vector3i hi = b.hi.cwiseMin(w.Hi()) - w.origin;
  if ((lo.array() > hi.array()).any()) return;
  any_block_ = true;
  uint8_t* om = block_out_.data();
  for (int bz = lo.z() >> kBlockLog2; bz <= hi.z() >> kBlockLog2; ++bz)
    for (int by = lo.y() >> kBlockLog2; by <= hi.y() >> kBlockLog2; ++by)
      for (int bx = lo.x() >> kBlockLog2; bx <= hi.x() >> kBlockLog2; ++bx) om[bx + nb_ * (by + nb_ * bz)] = 1;
}

namespace {

// calls f(row, y, z, x_lo, x_hi, dyz) for each row (y, z) of window w within
// reach of c: the voxels (x_lo..x_hi, y, z), row the storage of (0, y, z), at
// squared distance dyz + (x - c.x)^2 below the truncation t2 (reach_x per dyz)
template <class F>
void ForReach(const VoxelWindow& w, const Eigen::Vector3i& c, int reach, const std::vector<int>& reach_x, float t2,
              F&& f) {
  const Eigen::Vector3i lo = (c - Eigen::Vector3i::Constant(reach)).cwiseMax(w.origin);
  const Eigen::Vector3i hi = (c + Eigen::Vector3i::Constant(reach)).cwiseMin(w.Hi());
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y) {
      const int dyz = (y - c.y()) * (y - c.y()) + (z - c.z()) * (z - c.z());
      if (!(static_cast<float>(dyz) < t2)) continue;
      const int xr = reach_x[dyz];  // largest |dx| with dyz + dx^2 below the truncation
      const int x_lo = std::max(lo.x(), c.x() - xr), x_hi = std::min(hi.x(), c.x() + xr);
      if (x_lo <= x_hi) f(w.Storage(0, y, z), y, z, x_lo, x_hi, dyz);
    }
}

}  // namespace

// a voxel that became free: mark the blocks of the voxels that had it as a
// nearest obstacle (the field still holds the last update's values); many of
// them: the blocks within its reach
void DistanceField::MarkFreed(const VoxelWindow& w, const OccupancyView& occ) {
  uint8_t* om = block_out_.data();
  const bool check_removed = removed_.size() <= kMaxDirect;
  for (const Eigen::Vector3i& c : removed_) {
    if (w.ContainsIndex(c) && occ.Occupied(w.Storage(c))) continue;  // occupied again
    if (!check_removed) {
      MarkBox(w, Cube(c, reach_vox_));
      continue;
    }
    ForReach(w, c, reach_vox_, reach_x_, trunc2_vox_, [&](size_t row, int y, int z, int x_lo, int x_hi, int dyz) {
      const float dyzf = static_cast<float>(dyz);
      // storage is contiguous along x up to the wrap
      for (int a = x_lo; a <= x_hi;) {
        const int b = std::min(x_hi, a + (w.mask - (a & w.mask)));
        const float* e = edt2_.data() + (row | static_cast<size_t>(a & w.mask));
        const float* q = sq_.data() + (a - c.x() + reach_vox_);
        int nearest = 0;  // (a count, which vectorises)
        for (int i = 0; i <= b - a; ++i) nearest += e[i] == dyzf + q[i];
        if (nearest > 0) {
          const int oy = (y - w.origin.y()) >> kBlockLog2, oz = (z - w.origin.z()) >> kBlockLog2;
          for (int i = 0; i <= b - a; ++i)
            if (e[i] == dyzf + q[i]) om[((a + i - w.origin.x()) >> kBlockLog2) + nb_ * (oy + nb_ * oz)] = 1;
          any_block_ = true;
        }
        a = b + 1;
      }
    });
  }
}

// a voxel that became occupied: the field within its reach is at most the
// squared distance to it (exact there unless recomputed anyway); many of
// them: recompute the blocks within reach
void DistanceField::LowerAdded(const VoxelWindow& w, const OccupancyView& occ) {
  const bool direct_added = added_.size() <= kMaxDirect;
  for (const Eigen::Vector3i& c : added_) {
    if (!w.ContainsIndex(c) || !occ.Occupied(w.Storage(c))) continue;  // free again or gone
    if (!direct_added) {
      MarkBox(w, Cube(c, reach_vox_));
      continue;
    }
    ForReach(w, c, reach_vox_, reach_x_, trunc2_vox_, [&](size_t row, int, int, int x_lo, int x_hi, int dyz) {
      const float dyzf = static_cast<float>(dyz);
      // storage is contiguous along x up to the wrap
      for (int a = x_lo; a <= x_hi;) {
        const int b = std::min(x_hi, a + (w.mask - (a & w.mask)));
        float* e = edt2_.data() + (row | static_cast<size_t>(a & w.mask));
        const float* q = sq_.data() + (a - c.x() + reach_vox_);
        for (int i = 0; i <= b - a; ++i) e[i] = std::min(e[i], dyzf + q[i]);
        a = b + 1;
      }
    });
  }
}

void DistanceField::Update(const VoxelWindow& w, const OccupancyView& occ) {
  if (!Pending()) return;
  // blocks to recompute (window-relative)
  std::fill(block_out_.begin(), block_out_.end(), all_dirty_ ? 1 : 0);
  any_block_ = all_dirty_;
  if (!all_dirty_) {
    for (const VoxelBox& b : stale_) MarkBox(w, b);
    MarkFreed(w, occ);
    LowerAdded(w, occ);
  }
  added_.clear();
  removed_.clear();
  stale_.clear();
  all_dirty_ = false;
  Plan plan;
  if (!any_block_ || !PlanBlocks(&plan)) return;
  // storage offsets of the window-relative indices along y and z
  for (int r = 0; r < n_; ++r) {
    off_y_[r] = ((w.origin.y() + r) & w.mask) << log2_;
    off_z_[r] = ((w.origin.z() + r) & w.mask) << (2 * log2_);
  }
  PassZ(w, occ, plan);
  PassY(plan);
  PassX(w, plan);
}

// the block boxes of the output blocks and of the blocks each pass computes
// (each pass is a min over |d| <= reach, so it computes exactly the blocks the
// next one reads); false when no block is marked
bool DistanceField::PlanBlocks(Plan* plan) {
  const int nb = nb_;
  const int kb = (reach_vox_ + kBlock - 1) >> kBlockLog2;  // reach in blocks
  const uint8_t* om = block_out_.data();
  auto bidx = [nb](int bx, int by, int bz) { return bx + nb * (by + nb * bz); };
  Eigen::Vector3i olo = Eigen::Vector3i::Constant(nb), ohi = Eigen::Vector3i::Constant(-1);
  for (int bz = 0; bz < nb; ++bz)
    for (int by = 0; by < nb; ++by)
      for (int bx = 0; bx < nb; ++bx)
        if (om[bidx(bx, by, bz)]) {
          olo = olo.cwiseMin(Eigen::Vector3i(bx, by, bz));
          ohi = ohi.cwiseMax(Eigen::Vector3i(bx, by, bz));
        }
  if (olo.x() > ohi.x()) return false;
  // y-pass blocks: output blocks grown along x; z-pass blocks: those grown along y
  plan->olo = olo;
  plan->ohi = ohi;
  plan->ylo = Eigen::Vector3i(std::max(0, olo.x() - kb), olo.y(), olo.z());
  plan->yhi = Eigen::Vector3i(std::min(nb - 1, ohi.x() + kb), ohi.y(), ohi.z());
  plan->zlo = Eigen::Vector3i(plan->ylo.x(), std::max(0, olo.y() - kb), olo.z());
  plan->zhi = Eigen::Vector3i(plan->yhi.x(), std::min(nb - 1, ohi.y() + kb), ohi.z());
  std::fill(block_y_.begin(), block_y_.end(), 0);
  std::fill(block_z_.begin(), block_z_.end(), 0);
  // dst over [lo, hi]: src grown by kb blocks along axis (0: x, 1: y)
  auto grow = [&](const uint8_t* src, uint8_t* dst, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                  int axis) {
    for (int bz = lo.z(); bz <= hi.z(); ++bz)
      for (int by = lo.y(); by <= hi.y(); ++by)
        for (int bx = lo.x(); bx <= hi.x(); ++bx) {
          Eigen::Vector3i b(bx, by, bz);
          const int c = b[axis];
          uint8_t any = 0;
          for (b[axis] = std::max(0, c - kb); b[axis] <= std::min(nb - 1, c + kb); ++b[axis])
            any |= src[bidx(b.x(), b.y(), b.z())];
          dst[bidx(bx, by, bz)] = any;
        }
  };
  grow(om, block_y_.data(), plan->ylo, plan->yhi, 0);
  grow(block_y_.data(), block_z_.data(), plan->zlo, plan->zhi, 1);
  return true;
}

namespace {

// calls f(by, bz, x_lo, x_hi) for each run of consecutive marked blocks (of
// nb per axis) along x in the block box [lo, hi], x in voxels
template <class F>
void ForRuns(const uint8_t* m, int nb, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, int block_log2, F&& f) {
  auto bidx = [nb](int bx, int by, int bz) { return bx + nb * (by + nb * bz); };
  for (int bz = lo.z(); bz <= hi.z(); ++bz)
    for (int by = lo.y(); by <= hi.y(); ++by)
      for (int bx = lo.x(); bx <= hi.x();) {
        if (!m[bidx(bx, by, bz)]) {
          ++bx;
          continue;
        }
        int bx1 = bx + 1;
        while (bx1 <= hi.x() && m[bidx(bx1, by, bz)]) ++bx1;
        f(by, bz, bx << block_log2, bx1 << block_log2);
        bx = bx1;
      }
}

// calls f(a, b) for the parts of [x_lo, x_hi) on either side of the seam
// (the relative x stored at storage x = 0; 0: none)
template <class F>
void SplitAtSeam(int seam, int x_lo, int x_hi, F&& f) {
  if (seam > x_lo && seam < x_hi) {
    f(x_lo, seam);
    f(seam, x_hi);
  } else {
    f(x_lo, x_hi);
  }
}

}  // namespace

// pass z on the binary occupancy: squared distance to the nearest occupied
// voxel along z, by a forward and a backward scan, for each run of block
// columns (along x) holding z-pass blocks, over the z blocks of any of them;
// scratch layout: x fastest, x and y padded by the reach with +inf
void DistanceField::PassZ(const VoxelWindow& w, const OccupancyView& occ, const Plan& plan) {
  const int nb = nb_, r = reach_vox_, pitch = n_ + 2 * r;
  const size_t slab = static_cast<size_t>(pitch) * pitch;
  const uint8_t* zm = block_z_.data();
  const int ox = w.origin.x() & w.mask;
  const int seam = (n_ - ox) & w.mask;
  const float* lo = occ.log_odds;
  const float thr = occ.threshold;
  const float t2 = trunc2_vox_;
  const float fbig = static_cast<float>(4 * n_ + 4);
  float* acc = row_acc_.data();
  const Eigen::Vector3i& zlo = plan.zlo;
  const Eigen::Vector3i& zhi = plan.zhi;
  // the z range of block column (cx, by): false when it has none
  auto column_z = [&](int cx, int by, int* z0, int* z1) {
    *z0 = nb;
    *z1 = -1;
    for (int bz = zlo.z(); bz <= zhi.z(); ++bz)
      if (zm[cx + nb * (by + nb * bz)]) {
        *z0 = std::min(*z0, bz);
        *z1 = bz;
      }
    return *z1 >= 0;
  };
  for (int by = zlo.y(); by <= zhi.y(); ++by)
    for (int bx = zlo.x(); bx <= zhi.x();) {
      int bz0 = 0, bz1 = 0;
      if (!column_z(bx, by, &bz0, &bz1)) {
        ++bx;
        continue;
      }
      int bxe = bx + 1;
      for (int c0 = 0, c1 = 0; bxe <= zhi.x() && column_z(bxe, by, &c0, &c1); ++bxe) {
        bz0 = std::min(bz0, c0);
        bz1 = std::max(bz1, c1);
      }
      const int z_lo = bz0 << kBlockLog2, z_hi = ((bz1 + 1) << kBlockLog2) - 1;
      const int zs = std::max(0, z_lo - r), ze = std::min(n_ - 1, z_hi + r);
      for (int ry = by << kBlockLog2; ry < (by + 1) << kBlockLog2; ++ry)
        SplitAtSeam(seam, bx << kBlockLog2, bxe << kBlockLog2, [&](int a, int b) {
          ScanZ(lo + off_y_[ry] + ((ox + a) & w.mask), off_z_.data(), zs, ze, z_lo, z_hi, b - a, thr, t2, fbig,
                pass_z_.data() + static_cast<size_t>(a + r) + static_cast<size_t>(ry + r) * pitch, slab, acc);
        });
      bx = bxe;
    }
}

// pass y: min over dy of the z pass at y + dy plus dy^2
void DistanceField::PassY(const Plan& plan) {
  const int r = reach_vox_, pitch = n_ + 2 * r;
  const size_t slab = static_cast<size_t>(pitch) * pitch;
  float* acc = row_acc_.data();
  ForRuns(block_y_.data(), nb_, plan.ylo, plan.yhi, kBlockLog2, [&](int by, int bz, int x_lo, int x_hi) {
    for (int rz = bz << kBlockLog2; rz < (bz + 1) << kBlockLog2; ++rz)
      for (int ry = by << kBlockLog2; ry < (by + 1) << kBlockLog2; ++ry) {
        const size_t at = static_cast<size_t>(x_lo + r) + static_cast<size_t>(ry + r) * pitch +
                          static_cast<size_t>(rz) * slab;
        MinPlusRows(pass_z_.data() + at, pitch, -r, r, x_hi - x_lo, acc);
        std::copy(acc, acc + (x_hi - x_lo), pass_y_.data() + at);
      }
  });
}

// pass x into the field: min over dx of the y pass at x + dx plus dx^2
void DistanceField::PassX(const VoxelWindow& w, const Plan& plan) {
  const int r = reach_vox_, pitch = n_ + 2 * r;
  const size_t slab = static_cast<size_t>(pitch) * pitch;
  const int ox = w.origin.x() & w.mask;
  const int seam = (n_ - ox) & w.mask;
  const float t2 = trunc2_vox_;
  float* acc = row_acc_.data();
  float* edt = edt2_.data();
  ForRuns(block_out_.data(), nb_, plan.olo, plan.ohi, kBlockLog2, [&](int by, int bz, int x_lo, int x_hi) {
    for (int rz = bz << kBlockLog2; rz < (bz + 1) << kBlockLog2; ++rz)
      for (int ry = by << kBlockLog2; ry < (by + 1) << kBlockLog2; ++ry) {
        const size_t at = static_cast<size_t>(x_lo + r) + static_cast<size_t>(ry + r) * pitch +
                          static_cast<size_t>(rz) * slab;
        MinPlusRows(pass_y_.data() + at, 1, -r, r, x_hi - x_lo, acc);
        float* out = edt + (off_y_[ry] | off_z_[rz]);
        SplitAtSeam(seam, x_lo, x_hi, [&](int a, int b) {
          float* o = out + ((ox + a) & w.mask);
          const float* in = acc + (a - x_lo);
          for (int i = 0; i < b - a; ++i) o[i] = in[i] < t2 ? in[i] : kInf;
        });
      }
  });
}

}  // namespace asaa::core
