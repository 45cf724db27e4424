#include "core/gaze_planner.hpp"
#include <gtest/gtest.h>
