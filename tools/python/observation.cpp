#include "tools/python/observation.hpp"

#include <algorithm>
#include <cstdint>

#include <pybind11/numpy.h>

namespace asaa::tools {
namespace py = pybind11;
namespace {

py::array_t<double> Vector(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  std::copy(v.data(), v.data() + 3, a.mutable_data());
  return a;
}

py::array_t<double> Array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// the confirmed tracks as arrays over the k tracks (docs/POLICIES.md)
py::dict Tracks(const std::vector<core::GazeTrack>& tracks) {
  const auto k = static_cast<py::ssize_t>(tracks.size());
  py::array_t<std::int64_t> id(k);
  py::array_t<double> p_W({k, py::ssize_t{3}}), v_W({k, py::ssize_t{3}}), P_W({k, py::ssize_t{3}, py::ssize_t{3}});
  py::array_t<double> radius_m(k), height_m(k), last_seen_s(k);
  auto ids = id.mutable_unchecked<1>();
  auto p = p_W.mutable_unchecked<2>();
  auto v = v_W.mutable_unchecked<2>();
  auto cov = P_W.mutable_unchecked<3>();
  auto r = radius_m.mutable_unchecked<1>();
  auto h = height_m.mutable_unchecked<1>();
  auto seen = last_seen_s.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < k; ++i) {
    const core::GazeTrack& t = tracks[static_cast<size_t>(i)];
    ids(i) = t.id;
    for (py::ssize_t a = 0; a < 3; ++a) {
      p(i, a) = t.p_W(a);
      v(i, a) = t.v_W(a);
      for (py::ssize_t b = 0; b < 3; ++b) cov(i, a, b) = t.P_W(a, b);
    }
    r(i) = t.radius_m;
    h(i) = t.height_m;
    seen(i) = t.last_seen_s;
  }
  py::dict d;
  d["id"] = id;
  d["p_W"] = p_W;
  d["v_W"] = v_W;
  d["P_W"] = P_W;
  d["radius_m"] = radius_m;
  d["height_m"] = height_m;
  d["last_seen_s"] = last_seen_s;
  return d;
}

// the observation as a dict of floats, bools, strings and float64 arrays
}  // namespace

py::dict ObservationDict(const core::GazeObservation& obs) {
  py::dict d;
  d["t_s"] = obs.t_s;
  d["p_W"] = Vector(obs.p_W);
  d["v_W"] = Vector(obs.v_W);
  d["body_yaw_W"] = obs.body_yaw_W;
  d["hinge_rad"] = obs.hinge_rad;
  d["camera_yaw_W"] = obs.camera_yaw_W;
  d["has_goal"] = obs.has_goal;
  d["goal_W"] = Vector(obs.goal_W);
  d["v_planned_W"] = Vector(obs.v_planned_W);
  d["has_path"] = obs.has_path;
  d["chosen_dir_W"] = obs.chosen_dir_W;
  d["sud_dirs_W"] = Array(obs.sud_dirs_W);
  d["sud_values"] = Array(obs.sud_values);
  d["sud_l_min"] = obs.sud_l_min;
  d["sud_l_max"] = obs.sud_l_max;
  d["tracks"] = Tracks(obs.tracks);
  d["hfov_rad"] = obs.hfov_rad;
  d["rate_max_rad_s"] = obs.rate_max_rad_s;
  d["actuator"] = NameOf(obs.actuator);
  d["last_target_yaw_W"] = obs.last_target_yaw_W;
  return d;
}

}  // namespace asaa::tools
