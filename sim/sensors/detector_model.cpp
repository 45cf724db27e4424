#include "sim/sensors/detector_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace asaa::sim {

namespace {
struct Blob {
  int count = 0;
  int u_min = 1 << 30, v_min = 1 << 30, u_max = -1, v_max = -1;
  std::vector<float> depths;
};
}  // namespace

DetectorModel::DetectorModel(const DetectorParams& params, const core::CameraIntrinsics& K)
    : p_(params), K_(K) {}

double DetectorModel::MissProbability(double z_m, double occluded_fraction) const {
  const double p = p_.miss_prob_near + p_.miss_prob_per_m * z_m +
                   p_.occlusion_miss_gain * std::clamp(occluded_fraction, 0.0, 1.0);
  return std::clamp(p, 0.0, 1.0);
}

std::vector<core::BoundingBox> DetectorModel::Detect(
    const DepthIdFrame& frame, std::mt19937_64* rng,
    const std::vector<PedestrianState>* peds,
    const std::function<const DepthIdFrame&()>& full_frame) const {
  std::vector<core::BoundingBox> boxes;
  if (!p_.enabled) return boxes;
  const int w = frame.width, h = frame.height;
  auto check_ids = [&](const DepthIdFrame& f) {
    if (f.width != w || f.height != h || f.instance.size() != static_cast<size_t>(w) * static_cast<size_t>(h))
      throw std::invalid_argument("detector: the frame has no instance image (rendered depth only)");
  };
  check_ids(frame);
  const bool culled = std::isfinite(frame.cull_depth_m);
  if (culled && !(frame.cull_depth_m >= p_.max_range_m))
    throw std::invalid_argument("detector: the frame is culled at " + std::to_string(frame.cull_depth_m) +
                                " m, within detector.max_range_m (" + std::to_string(p_.max_range_m) + ")");
  std::map<int, Blob> blobs;
  int static_px = 0;
  int static_exact = 0;  // static pixels of depth in (0, cull], the full scene's
  const int32_t* instance = frame.instance.data();
  const double cull = frame.cull_depth_m;
  int last_id = kInstanceNone;
  Blob* last = nullptr;  // the blob of last_id: neighbours mostly share an id
  for (int v = 0; v < h; ++v) {
    const size_t row = static_cast<size_t>(v) * w;
    // the row's static pixels counted (a loop without branches), then its
    // pedestrians' pixels, if any, into their blobs
    int ped_px = 0;
    for (int u = 0; u < w; ++u) {
      const int id = instance[row + u];
      const float z = frame.depth_m[row + u];
      const bool is_static = (id >= 0) & !IsPedestrianInstance(id);
      static_px += is_static;
      static_exact += is_static & (z > 0.0f) & (z <= cull);
      ped_px += IsPedestrianInstance(id);
    }
    if (ped_px == 0) continue;
    for (int u = 0; u < w; ++u) {
      const size_t i = row + u;
      const int id = instance[i];
      if (!IsPedestrianInstance(id)) continue;
      if (last == nullptr || id != last_id) {
        last = &blobs[id];  // std::map: the reference stays valid
        last_id = id;
      }
      Blob& b = *last;
      ++b.count;
      b.u_min = std::min(b.u_min, u);
      b.u_max = std::max(b.u_max, u);
      b.v_min = std::min(b.v_min, v);
      b.v_max = std::max(b.v_max, v);
      b.depths.push_back(frame.depth_m[i]);
    }
  }
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto jitter = [&](double x) { return p_.jitter_px > 0.0 ? x + p_.jitter_px * gauss(*rng) : x; };
  auto clamp_box = [&](core::BoundingBox* b) {
    b->u_min = std::clamp(b->u_min, 0.0, static_cast<double>(w));
    b->u_max = std::clamp(b->u_max, 0.0, static_cast<double>(w));
    b->v_min = std::clamp(b->v_min, 0.0, static_cast<double>(h));
    b->v_max = std::clamp(b->v_max, 0.0, static_cast<double>(h));
    if (b->u_max < b->u_min + 1.0) b->u_max = std::min(static_cast<double>(w), b->u_min + 1.0);
    if (b->v_max < b->v_min + 1.0) b->v_max = std::min(static_cast<double>(h), b->v_min + 1.0);
  };
  for (auto& [id, b] : blobs) {  // std::map: ascending ids, deterministic
    if (b.count < p_.min_visible_px) continue;
    auto mid = b.depths.begin() + static_cast<std::ptrdiff_t>(b.depths.size() / 2);
    std::nth_element(b.depths.begin(), mid, b.depths.end());
    const double z = *mid;
    if (z > p_.max_range_m) continue;
    double r = 0.25, hh = 1.75;
    if (peds != nullptr) {
      for (const auto& ps : *peds) {
        if (PedestrianInstance(ps.id) == id) {
          r = ps.radius_m;
          hh = ps.height_m;
          break;
        }
      }
    }
    // occluded (or truncated) fraction from the box against the unoccluded
    // silhouette at this distance: its height (view independent) and a lower
    // bound of its width (the side view's torso)
    const double z_axis = z + 0.5 * r;
    const double expected_h = K_.fy * hh / z_axis, expected_w = K_.fx * 1.1 * r / z_axis;
    const double box_h = b.v_max - b.v_min + 1.0, box_w = b.u_max - b.u_min + 1.0;
    const double vis_h = std::clamp(box_h / expected_h, 0.0, 1.0);
    const double vis_w = std::clamp(box_w / expected_w, 0.0, 1.0);
    const double occluded = 1.0 - vis_h * vis_w;
    const double p_miss = MissProbability(z, occluded);
    const double roll = unif(*rng);  // always drawn: the stream does not depend on jitter
    if (roll < p_miss) continue;
    core::BoundingBox box;
    box.u_min = jitter(b.u_min);
    box.v_min = jitter(b.v_min);
    box.u_max = jitter(b.u_max + 1.0);
    box.v_max = jitter(b.v_max + 1.0);
    clamp_box(&box);
    box.label = 0;
    box.score = std::clamp(1.0 - 0.5 * p_miss, 0.05, 1.0);
    boxes.push_back(box);
  }
  // rare false positive on static geometry: a person-sized box at a random
  // static pixel of the full scene. A culled frame has the full scene's
  // static pixels within its cull depth; if it has none there, or to place
  // a box, the full frame is rendered
  const DepthIdFrame* fp = &frame;
  auto use_full = [&]() {
    if (!full_frame) throw std::invalid_argument("detector: a culled frame needs its full frame for false positives");
    fp = &full_frame();
    check_ids(*fp);
    if (std::isfinite(fp->cull_depth_m)) throw std::invalid_argument("detector: the full frame is culled too");
    static_px = 0;
    for (const int32_t id : fp->instance) static_px += id >= 0 && !IsPedestrianInstance(id);
  };
  if (p_.false_positive_rate > 0.0 && culled && static_exact == 0) use_full();
  if (p_.false_positive_rate > 0.0 && static_px > 0 && unif(*rng) < p_.false_positive_rate) {
    if (fp == &frame && culled) use_full();
    std::uniform_int_distribution<int> pick(0, static_px - 1);
    int k = pick(*rng);
    for (size_t i = 0; i < fp->instance.size(); ++i) {
      const int id = fp->instance[i];
      if (id < 0 || IsPedestrianInstance(id)) continue;
      if (k-- > 0) continue;
      const double z = std::max(0.5, static_cast<double>(fp->depth_m[i]));
      const double u = static_cast<double>(i % static_cast<size_t>(w)) + 0.5;
      const double v = static_cast<double>(i / static_cast<size_t>(w)) + 0.5;
      const double bh = K_.fy * 1.7 / z, bw = K_.fx * 0.5 / z;
      core::BoundingBox box;
      box.u_min = u - 0.5 * bw;
      box.u_max = u + 0.5 * bw;
      box.v_min = v - 0.5 * bh;
      box.v_max = v + 0.5 * bh;
      clamp_box(&box);
      box.label = 0;
      box.score = 0.3 + 0.3 * unif(*rng);
      boxes.push_back(box);
      break;
    }
  }
  return boxes;
}

}  // namespace asaa::sim
