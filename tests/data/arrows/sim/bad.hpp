#pragma once
// a fixture of the arrow check: each include below breaks a rule
#include "core/map/local_map.hpp"
#include "scenarios/episode.hpp"
#include "core/pipeline.hpp"  // allowed
