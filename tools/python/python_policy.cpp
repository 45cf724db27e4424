#include "tools/python/python_policy.hpp"

#include "tools/python/observation.hpp"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "core/module_timer.hpp"
#include "scenarios/episode.hpp"

namespace py = pybind11;

namespace asaa::tools {

namespace {

// the embedded interpreter, started by the first Python policy and finalised
// at exit; between calls no thread holds the GIL (each call takes it)
class Interpreter {
 public:
  Interpreter() {
    if (Py_IsInitialized()) return;  // inside Python (the asaa package): its interpreter
    owned_ = true;
    py::initialize_interpreter();
    saved_ = PyEval_SaveThread();
  }
  ~Interpreter() {
    if (!owned_) return;
    PyEval_RestoreThread(saved_);
    py::finalize_interpreter();
  }
  Interpreter(const Interpreter&) = delete;
  Interpreter& operator=(const Interpreter&) = delete;

 private:
  PyThreadState* saved_ = nullptr;
  bool owned_ = false;
};

void StartInterpreter() {
  static std::once_flag once;
  static std::unique_ptr<Interpreter> interpreter;
  std::call_once(once, [] { interpreter = std::make_unique<Interpreter>(); });
}

// the traceback of the Python exception being handled, as Python prints it
std::string Traceback(const py::error_already_set& e) {
  try {
    const py::object format = py::module_::import("traceback").attr("format_exception");
    std::string text;
    for (const py::handle line : format(e.type(), e.value(), e.trace())) text += line.cast<std::string>();
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  } catch (const std::exception&) {
    return e.what();
  }
}

// a module name for the file: asaa_policy_<stem>, letters, digits and '_' only
std::string ModuleName(const std::string& file) {
  std::string name = "asaa_policy_" + std::filesystem::path(file).stem().string();
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}


std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", s);
  return buf;
}

// a policy's budget is its own work on the thread's CPU clock, not the
// waits of a loaded machine (a wall-clock budget failed runs at random)
using core::ThreadCpuSeconds;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  return v[mid];
}

}  // namespace

struct PythonPolicy::Impl {
  py::object instance;
  py::object plan;               // instance.plan
  py::object is_real;            // numbers.Real, to check plan()'s return
  bool timing = false;           // ASAA_POLICY_TIMING=1: a summary on stderr at the end
  // per call (us): the whole Plan (the observation, the call, the check),
  // wall clock and this thread's CPU time, and plan() alone, CPU time
  std::vector<double> total_us, total_cpu_us, call_cpu_us;
};

PythonPolicy::PythonPolicy(const core::GazePolicyContext& context)
    : name_(context.name), budget_s_(context.budget_s), impl_(std::make_unique<Impl>()) {
  const std::string who = "gaze policy \"" + name_ + "\": ";
  const size_t colon = name_.rfind(':');
  if (!scenarios::IsPythonPolicy(name_)) throw std::runtime_error(who + "expected path/to/file.py:Class");
  const std::string file = name_.substr(0, colon);
  const std::string cls = name_.substr(colon + 1);
  if (!std::filesystem::is_regular_file(file))
    throw std::runtime_error(who + "cannot open the Python file \"" + file + "\"");
  const char* timing = std::getenv("ASAA_POLICY_TIMING");
  impl_->timing = timing != nullptr && std::string(timing) == "1";

  StartInterpreter();
  py::gil_scoped_acquire gil;  // released last: the Python objects below go first
  std::string stage = "loading " + file;
  try {
    // load the file as a module of its own, then build Class()
    const py::module_ util = py::module_::import("importlib.util");
    const std::string module_name = ModuleName(file);
    const py::object spec = util.attr("spec_from_file_location")(module_name, file);
    if (spec.is_none()) throw std::runtime_error(who + "cannot load \"" + file + "\" as a Python module");
    const py::object module = util.attr("module_from_spec")(spec);
    py::module_::import("sys").attr("modules")[py::str(module_name)] = module;
    spec.attr("loader").attr("exec_module")(module);
    if (!py::hasattr(module, cls.c_str())) {
      std::string names;
      for (const auto& kv : module.attr("__dict__").cast<py::dict>()) {
        if (!py::isinstance<py::type>(kv.second)) continue;
        if (kv.second.attr("__module__").cast<std::string>() != module_name) continue;
        names += (names.empty() ? "" : ", ") + kv.first.cast<std::string>();
      }
      throw std::runtime_error(who + "\"" + file + "\" defines no class \"" + cls + "\" (its classes: " +
                               (names.empty() ? "none" : names) + ")");
    }
    stage = "building " + cls + "()";
    const py::object instance = module.attr(cls.c_str())();
    if (!py::hasattr(instance, "plan") || !PyCallable_Check(instance.attr("plan").ptr()))
      throw std::runtime_error(who + "class \"" + cls + "\" has no method plan(observation)");
    stage = "importing numpy";
    py::module_::import("numpy");
    impl_->instance = instance;
    impl_->plan = instance.attr("plan");
    impl_->is_real = py::module_::import("numbers").attr("Real");
  } catch (const py::error_already_set& e) {
    throw std::runtime_error(who + stage + " raised:\n" + Traceback(e));
  }
}

PythonPolicy::~PythonPolicy() {
  if (impl_->timing && !impl_->total_us.empty()) {
    double cpu_us = 0.0;
    for (double us : impl_->total_cpu_us) cpu_us += us;
    std::fprintf(stderr,
                 "gaze policy \"%s\": %zu calls; per call, CPU: median %.1f us (plan() alone %.1f us); "
                 "wall clock: median %.1f us, max %.1f us; CPU in all %.3f s\n",
                 name_.c_str(), impl_->total_us.size(), Median(impl_->total_cpu_us), Median(impl_->call_cpu_us),
                 Median(impl_->total_us), *std::max_element(impl_->total_us.begin(), impl_->total_us.end()),
                 cpu_us * 1e-6);
  }
  py::gil_scoped_acquire gil;
  impl_.reset();
}

core::GazeTarget PythonPolicy::Plan(const core::GazeObservation& obs) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  const double cpu_t0_s = ThreadCpuSeconds();
  py::gil_scoped_acquire gil;
  double yaw_W = 0.0;
  double cpu_s = 0.0;  // plan() alone, this thread's CPU time (s)
  try {
    const py::dict observation = ObservationDict(obs);
    const double cpu0_s = ThreadCpuSeconds();
    const py::object r = impl_->plan(observation);
    cpu_s = ThreadCpuSeconds() - cpu0_s;
    // a real number (int, float, numpy scalar), not a bool, and finite
    const bool real = !py::isinstance<py::bool_>(r) && PyObject_IsInstance(r.ptr(), impl_->is_real.ptr()) == 1;
    if (!real)
      throw std::runtime_error("plan() returned " + py::repr(r).cast<std::string>() + " of type " +
                               py::str(py::type::handle_of(r).attr("__name__")).cast<std::string>() +
                               "; expected a real number, the camera axis' target world yaw (rad)");
    yaw_W = r.cast<double>();
  } catch (const py::error_already_set& e) {
    throw std::runtime_error("plan() raised:\n" + Traceback(e));
  }
  if (!std::isfinite(yaw_W))
    throw std::runtime_error("plan() returned " + std::to_string(yaw_W) + "; expected a finite world yaw (rad)");
  if (cpu_s > budget_s_)
    throw std::runtime_error("plan() took " + Seconds(cpu_s) + " s of CPU time, over policy.budget_s = " +
                             Seconds(budget_s_) + " s");
  if (impl_->timing) {
    impl_->total_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    impl_->total_cpu_us.push_back((ThreadCpuSeconds() - cpu_t0_s) * 1e6);
    impl_->call_cpu_us.push_back(cpu_s * 1e6);
  }
  return core::GazeTarget{yaw_W, std::nullopt};
}

void RegisterPythonPolicies() {
  static std::once_flag once;
  std::call_once(once, [] {
    core::RegisterGazePolicyResolver(
        [](const std::string& name) { return scenarios::IsPythonPolicy(name); },
        [](const core::GazePolicyContext& c) { return std::unique_ptr<core::GazePolicy>(new PythonPolicy(c)); });
  });
}

}  // namespace asaa::tools
