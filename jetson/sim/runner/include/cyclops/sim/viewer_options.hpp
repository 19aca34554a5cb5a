#pragma once

// What a run gives the field's viewers (runner.hpp's RunOptions::viewer), and how often.

namespace cyclops::sim {

struct ViewerOptions {
  // The trucks' poses (/tf) and boxes (/trucks), per simulated second.
  double scene_hz = 20.0;
  // Camera frames and the lane detector's picture of them, per truck and simulated second, when
  // the run renders frames; 0 for none. The cameras run at 30 Hz; a viewer needs fewer, and
  // each one costs a JPEG encoding.
  double camera_hz = 5.0;
  int jpeg_quality = 80;
  // The lane detector's picture (the frame with its fits beside the bird's-eye view, twice a
  // frame's pixels in colour) is scaled by this before it is encoded: the costliest image.
  double lane_picture_scale = 0.5;
  // Jobs (messages, frames to encode) the viewer's worker may hold before the run waits for it.
  int queue_limit = 256;
};

}  // namespace cyclops::sim
