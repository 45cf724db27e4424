// The Python extension module asaa._asaa: an episode stepped from Python
// (scenarios::Episode), its observation, mission gaze commands, metrics and
// outputs. python/asaa/ wraps it (asaa.Episode, asaa.GazeEnv).
#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/pipeline.hpp"
#include "scenarios/episode.hpp"
#include "tools/experiment/run_output.hpp"
#include "tools/python/observation.hpp"
#include "tools/python/python_policy.hpp"

namespace py = pybind11;

namespace asaa::tools {
namespace {

// an episode with the scenario it flies (the Episode refers to it)
class PyEpisode {
 public:
  PyEpisode(const std::string& scenario, const std::string& paradigm, std::uint64_t seed,
            const std::vector<std::string>& sets, double duration_s)
      : scenario_(scenarios::LoadScenarioAs(scenario, paradigm, sets)) {
    scenarios::EpisodeOptions o;
    o.seed = seed;
    o.duration_s = duration_s;
    episode_ = std::make_unique<scenarios::Episode>(scenario_, o);
  }

  bool Step(double seconds) { return episode_->Step(seconds); }
  bool Done() const { return episode_->Done(); }
  double Time() const { return episode_->Time(); }

  py::dict Observation() const {
    const core::GazeObservation& obs = episode_->loop().robot().last_observation();
    if (obs.sud == nullptr) return py::dict();  // no gaze update yet
    return ObservationDict(obs);
  }

  void SetGaze(std::optional<double> yaw_W) { episode_->robot().SetGazeOverride(yaw_W); }

  py::dict Task() const {
    const scenarios::TaskState& ts = episode_->task();
    py::dict d;
    d["goal_W"] = std::vector<double>{ts.goal_W.x(), ts.goal_W.y(), ts.goal_W.z()};
    d["goal_changes"] = ts.goal_changes;
    // the street's one goal counts once it is reached; each arena capture counts
    const bool street = scenario_.config.task.type == scenarios::TaskType::kStreet;
    d["goals_reached"] = street ? (ts.done ? 1 : 0) : ts.goal_changes;
    d["collisions"] = static_cast<int>(ts.encounter_t_s.size());
    d["done"] = ts.done;
    return d;
  }

  py::object Metrics() {
    if (!metrics_) metrics_ = episode_->Finish();
    return py::module_::import("json").attr("loads")(metrics_->ToJson());
  }

  void Write(const std::string& dir) {
    if (!metrics_) metrics_ = episode_->Finish();
    WriteRunOutput(dir, scenario_, *metrics_);
  }

 private:
  scenarios::LoadedScenario scenario_;
  std::unique_ptr<scenarios::Episode> episode_;
  std::optional<sim::RunMetrics> metrics_;
};

}  // namespace
}  // namespace asaa::tools

PYBIND11_MODULE(_asaa, m) {
  using asaa::tools::PyEpisode;
  m.doc() = "ASAA-Sim episodes stepped from Python (see the asaa package)";
  asaa::tools::RegisterPythonPolicies();  // path/to/file.py:Class policies, in this interpreter
  m.def("paradigms", [] { return asaa::core::ParadigmNames(); });
  py::class_<PyEpisode>(m, "Episode")
      .def(py::init<const std::string&, const std::string&, std::uint64_t, const std::vector<std::string>&, double>(),
           py::arg("scenario"), py::arg("paradigm"), py::arg("seed"), py::arg("sets"), py::arg("duration_s"))
      .def("step", &PyEpisode::Step, py::arg("seconds"))
      .def_property_readonly("done", &PyEpisode::Done)
      .def_property_readonly("time", &PyEpisode::Time)
      .def("observation", &PyEpisode::Observation)
      .def("set_gaze", &PyEpisode::SetGaze, py::arg("yaw_W"))
      .def("task", &PyEpisode::Task)
      .def("metrics", &PyEpisode::Metrics)
      .def("write", &PyEpisode::Write, py::arg("dir"));
}
