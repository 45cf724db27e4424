#pragma once
// a fixture of the isolation check: core/ may not see the simulator
#include "sim/physics/world.hpp"
#include <yaml-cpp/yaml.h>
#include <Eigen/Core>  // allowed
