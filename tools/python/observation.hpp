#pragma once
// A gaze observation as Python sees it (docs/POLICIES.md): a dict of floats,
// bools, strings and float64 numpy arrays. Shared by the embedded policies
// (python_policy.cpp) and the extension module (module.cpp).

#include <pybind11/pybind11.h>

#include "core/gaze/gaze_policy.hpp"

namespace asaa::tools {

pybind11::dict ObservationDict(const core::GazeObservation& obs);

}  // namespace asaa::tools
