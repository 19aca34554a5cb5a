#pragma once

// Parameters of the trailer tracker, with the defaults for a 1/14 truck following another on
// an RPLidar A3 (10-15 Hz, 0.225-0.36 degree steps, about 1 cm range noise). YAML keys are the
// field names with degrees where the field is in radians (`sector_half_angle_deg`).

#include <numbers>

#include "cyclops/common/config.hpp"
#include "cyclops/common/geometry.hpp"
#include "cyclops/common/param_spec.hpp"
#include "cyclops/common/status.hpp"

namespace cyclops::perception {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;

struct LidarTrackerParams {
  // --- Mounting: the sensor frame in the truck frame.
  // The sensor's forward relative to the truck's (the original mounts the RPLidar with its -x
  // forward: pi).
  double mount_yaw_rad = 0.0;
  // The lidar's position in the truck frame. The gap is measured from here. Not a parameter:
  // the truck perception sets it from the truck geometry (lidar_forward_m, on the centreline).
  Vec2 mount_offset;

  // --- Which returns: beams within this angle of the truck's forward (truck frame). The
  // original's filter kept +-29.9 degrees; pi keeps everything.
  double sector_half_angle_rad = 30.0 * kDegToRad;

  // --- Grouping: adaptive breakpoint detector (Borges & Aldon 2004). Neighbours r, r' and
  // d apart break when d > r' sin(dphi) / sin(lambda - dphi) + 3 sigma_r. Chosen over
  // obstacle_detector's d_group + R d_p because it follows from the scan's own angular step
  // (0.225 or 0.36 degrees, the Hokuyo's 0.35, a skipped beam) instead of a second constant
  // that must be retuned with the mode, and it keeps a face seen this far from grazing whole.
  double breakpoint_incidence_rad = 10.0 * kDegToRad;  // lambda
  double range_sigma_m = 0.01;                         // sigma_r
  int min_group_points = 5;  // smaller groups (specks, mixed pixels) are dropped
  // Up to this many missing returns between two points may still join them (dropouts on a
  // dark or grazed face); a wider hole breaks, whatever the distance: across it the
  // breakpoint formula would accept anything (it grows without bound as dphi nears lambda).
  int max_beam_gap = 2;

  // --- Split and merge.
  // Split where a point lies farther than this from the group's least-squares line (and both
  // halves keep min_group_points). 4 sigma of the range noise: a flat face rarely splits.
  double split_distance_m = 0.04;
  // Neighbouring segments merge when their facing ends are this close and the union's line
  // passes within merge_spread_m of all four ends (re-joins faces cut by noise).
  double merge_separation_m = 0.06;
  double merge_spread_m = 0.02;
  // Extend each free segment end (a group boundary) by half the local point spacing: the true
  // edge lies on average half a beam beyond the last return.
  bool extend_free_ends = true;

  // --- Lane gate: the target's face centre must lie within lane_half_width_m of the own
  // path (a circular arc of the curvature passed with each scan) and its gap within range.
  // The K-Track lanes are 0.33 m wide, 0.35 m apart: 0.15 m keeps the adjacent lane out and
  // leaves room for the trailer's off-tracking.
  bool lane_gate = true;
  double lane_half_width_m = 0.15;
  // The target being followed is kept out to this offset: entering a curve, the own path's
  // curvature (from the lane ahead of the truck) lags the predecessor's, which is already in
  // the curve and off-tracking, so its face leaves the narrower gate for a few scans. Without
  // this the tracker would fall back to the next track in the gate: two trucks ahead, seen
  // across the curve. Below the adjacent lane's centre (0.35 m), and at least the lane gate.
  double keep_half_width_m = 0.25;
  double min_gap_m = 0.05;
  double max_gap_m = 5.0;

  // --- Tracking: constant velocity on gap and lateral offset, Kalman filtered.
  double association_gate_m = 0.2;  // predicted-to-measured distance for a match
  // The followed target's measured face can jump farther than that when what the lidar sees of
  // it changes (in a curve, the trailer's side joins its rear face in one line, then splits off
  // again). Left unmatched, the nearest unmatched observation within this distance and inside
  // the keep gate continues it: its position restarts there, its rate is kept.
  double reacquire_gate_m = 0.4;
  int birth_hits = 3;                // hits before a track may become the target
  int tentative_max_misses = 1;      // an unconfirmed track dies on more misses in a row
  double track_timeout_s = 0.3;      // a confirmed track unmeasured this long dies (lost target)
  double accel_noise_mps2 = 0.5;     // white-acceleration process noise (one sigma, per second)
  double gap_sigma_floor_m = 0.002;  // measurement sigma floor over the fit's own sigma
  double lateral_sigma_m = 0.01;     // measurement sigma of the face centre's lateral position
  int max_tracks = 64;
};

// Every key of the section `lidar_tracker`, its unit and range (docs/params.md lists them).
const ParamTable<LidarTrackerParams>& LidarTrackerParamTable();

// Refuses values the tracker cannot work with; the message names the key.
Status Validate(const LidarTrackerParams& params);

// Reads a mapping of the keys above; missing keys keep `defaults`, unknown keys and bad
// values are refused with the file, the key and the reason.
Result<LidarTrackerParams> ParseLidarTrackerParams(const ConfigNode& node,
                                                   const LidarTrackerParams& defaults = {});

}  // namespace cyclops::perception
