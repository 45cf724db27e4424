#pragma once
// The end voxel keys (core/map/end_voxels.hpp) of one depth image row, every
// pixel at once, for BackProjection: the point of each pixel's depth,
// clipped to max range, floored to its voxel and packed, then the hits
// inside an exclusion box dropped. Four pixels a step with AVX2 where the
// CPU has it, else one; both give the same keys bit for bit (the same IEEE
// operations in the same order, no FMA), which row_keys_test checks.

#include <cstdint>

namespace asaa::core {

/// What the keys of a row are made from: a pixel u at depth x (m) has its
/// point at p + x (d + col(u)) (m, world frame) and squared range
/// x^2 (q + col_a2(u)) (m^2); a point beyond max range is taken at depth far(u).
struct RowTerms {
  const float* depth;                               // (width) the row's depths (m; 0, NaN or inf: none)
  const double *col_x, *col_y, *col_z, *col_a2;     // (width) per column
  const double* far;                                // (width) the depth at max range
  double px, py, pz;                                // p: camera position (m)
  double dx, dy, dz;                                // d: the row's direction term
  double q;                                         // the row's squared-range term
  double inv_res;                                   // 1 / voxel edge (1/m)
  double min_r2, max_r2;                            // squared min and max range (m^2)
};

/// Which code computes the keys.
enum class RowKernel {
  kBest,    // AVX2 where the CPU has it, else scalar
  kScalar,  // one pixel a step
};

/// The keys of pixels [0, n) into keys[0, n): kEndHitBit set for a hit (a
/// depth in (0, inf) within max range), a point beyond max range keyed
/// without it (free space only), kNoEndKey without a depth or closer than
/// min range.
void RowKeys(const RowTerms& t, int n, uint64_t* keys, RowKernel kernel = RowKernel::kBest);

/// Each hit of keys[u0, u1] whose point lies in the box [lo, hi] (m, per
/// axis, inclusive) set to kNoEndKey.
void BoxOutHits(const RowTerms& t, const double* lo, const double* hi, int u0, int u1, uint64_t* keys,
                RowKernel kernel = RowKernel::kBest);

}  // namespace asaa::core
