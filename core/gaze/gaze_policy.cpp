#include "core/gaze/gaze_policy.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "core/units.hpp"

namespace asaa::core {

GazePolicy::~GazePolicy() = default;

GazeInput PlannerInput(const GazeObservation& obs) {
  GazeInput in;
  in.coordinate = obs.coordinate;
  in.reference_yaw_rad = obs.body_yaw_W;
  in.current_rad = obs.current_rad;
  in.last_planned_rad = obs.last_planned_rad;
  in.has_goal = obs.has_goal;
  const Eigen::Vector3d to_goal = obs.goal_W - obs.p_W;
  in.goal_dir_W = std::atan2(to_goal.y(), to_goal.x());
  in.v_W = obs.v_W.head<2>();
  in.v_planned_W = obs.v_planned_W.head<2>();
  in.has_path = obs.has_path;
  in.chosen_dir_W = obs.chosen_dir_W;
  in.v_max_mps = obs.v_max_mps;
  in.obstacles.reserve(obs.tracks.size());
  for (const GazeTrack& t : obs.tracks) {
    GazeObstacle g;
    g.p_rel_W = (t.p_W - obs.p_W).head<2>();
    g.v_rel_W = (t.v_W - obs.v_W).head<2>();
    in.obstacles.push_back(g);
  }
  in.sud = obs.sud;
  in.hfov_rad = obs.hfov_rad;
  return in;
}

namespace {

// a built-in planner of Sec. III-B as a policy: its angle in the actuator's coordinate
class PlannerPolicy final : public GazePolicy {
 public:
  PlannerPolicy(const std::string& planner, const GazeParams& gaze) : planner_(MakeGazePlanner(planner, gaze)) {}
  GazeTarget Plan(const GazeObservation& obs) override {
    if (obs.sud == nullptr) throw std::runtime_error("the built-in gaze planners need the SUD");
    const GazeResult r = planner_->Plan(PlannerInput(obs));
    return GazeTarget{r.yaw_W, r.angle_rad};
  }
  std::string Name() const override { return planner_->Name(); }

 private:
  std::unique_ptr<GazePlanner> planner_;
};

struct Resolver {
  std::function<bool(const std::string&)> accepts;
  GazePolicyFactory factory;
};

struct Registry {
  std::mutex mutex;
  std::map<std::string, GazePolicyFactory> named;
  std::vector<Resolver> resolvers;
  Registry() {
    for (const char* planner : {"multi_objective", "velocity"}) {
      named[planner] = [planner](const GazePolicyContext& c) {
        return std::unique_ptr<GazePolicy>(new PlannerPolicy(planner, c.gaze));
      };
    }
  }
};

Registry& TheRegistry() {
  static Registry r;
  return r;
}

}  // namespace

void RegisterGazePolicy(const std::string& name, GazePolicyFactory factory) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (name.empty()) throw std::invalid_argument("a gaze policy needs a name");
  if (!r.named.emplace(name, std::move(factory)).second)
    throw std::invalid_argument("gaze policy \"" + name + "\" is registered twice");
}

void RegisterGazePolicyResolver(std::function<bool(const std::string&)> accepts, GazePolicyFactory factory) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.resolvers.push_back({std::move(accepts), std::move(factory)});
}

std::vector<std::string> GazePolicyNames() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& kv : r.named) names.push_back(kv.first);
  return names;
}

bool IsGazePolicy(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (r.named.count(name) != 0) return true;
  return std::any_of(r.resolvers.begin(), r.resolvers.end(), [&](const Resolver& x) { return x.accepts(name); });
}

std::unique_ptr<GazePolicy> MakeGazePolicy(const GazePolicyContext& context) {
  GazePolicyFactory factory;
  {
    Registry& r = TheRegistry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.named.find(context.name);
    if (it != r.named.end()) {
      factory = it->second;
    } else {
      for (const Resolver& x : r.resolvers)
        if (x.accepts(context.name)) factory = x.factory;
    }
  }
  if (!factory) {
    std::string valid;
    for (const std::string& n : GazePolicyNames()) valid += (valid.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown gaze policy \"" + context.name + "\" (registered: " + valid +
                                "; or a Python file as path/to/file.py:Class)");
  }
  return factory(context);
}

}  // namespace asaa::core
