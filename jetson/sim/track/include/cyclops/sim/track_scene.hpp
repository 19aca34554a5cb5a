#pragma once

// A track's painted lines as a viewer's scene entity (/track, docs/viewers.md): every marking
// of every road as a line strip in the track's frame, "world". The simulator's runs and the
// control centre (given the track's file) draw the same lines.

#include "cyclops/comms/viewer/foxglove_messages.hpp"
#include "cyclops/sim/track.hpp"

namespace cyclops::sim {

comms::viewer::SceneEntity TrackScene(const Track& track, double step_m = 0.05);

}  // namespace cyclops::sim
