// The simulator's ground-truth file: ground_truth.jsonl beside a recording, one JSON object per
// frame (config/scenarios/README.md, "Ground truth"). Units are in the key names; angles in
// degrees, as for every human-facing output (docs/conventions.md).
#pragma once

#include <string>

#include "etde/sim/simulator.h"

namespace etde::sim {

// One line (no trailing newline) describing `truth`.
std::string GroundTruthJson(const FrameTruth& truth);

}  // namespace etde::sim
