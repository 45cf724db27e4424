#pragma once
// Gaze policies written in Python: a policy name path/to/file.py:Class
// (scenarios::IsPythonPolicy) loads the file as a module, builds Class() and
// calls its plan(observation) at every gaze update; the return value is the
// camera axis' target world yaw (rad). The observation's names, frames and
// units: docs/POLICIES.md. The interpreter is embedded and started only when
// the first Python policy is built, never in a run without one.

#include <memory>
#include <string>

#include "core/gaze/gaze_policy.hpp"

namespace asaa::tools {

/// One Python policy. Every failure throws std::runtime_error with the reason:
/// building it, a missing file, class or method, or a Python exception (with
/// its traceback), naming the policy; Plan, a Python exception (with its
/// traceback), a return that is not a finite real number, or a call that used
/// more CPU time than context.budget_s (the pipeline adds the policy's name
/// and the time).
class PythonPolicy final : public core::GazePolicy {
 public:
  explicit PythonPolicy(const core::GazePolicyContext& context);
  ~PythonPolicy() override;
  PythonPolicy(const PythonPolicy&) = delete;
  PythonPolicy& operator=(const PythonPolicy&) = delete;

  core::GazeTarget Plan(const core::GazeObservation& obs) override;
  [[nodiscard]] std::string Name() const override { return name_; }

 private:
  struct Impl;  // the Python objects (pybind11 stays out of this header)
  std::string name_;
  double budget_s_;
  std::unique_ptr<Impl> impl_;
};

/// Registers the resolver for path/to/file.py:Class names; call once from
/// main (it also links this library's object). Idempotent.
void RegisterPythonPolicies();

}  // namespace asaa::tools
