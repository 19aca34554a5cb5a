#pragma once

// The own path ahead as a circular arc of curvature kappa from the truck-frame origin, tangent
// to x: how far a point lies from it. Bending the gate with the curvature keeps a trailer
// that is ahead on the curve (and so well to one side of the straight axis) in the gate.

namespace cyclops::perception {

// Signed distance (left positive) of (x, y) from the arc; kappa > 0 turns left. Exact for the
// arc, and equal to y for kappa = 0, without a 1/kappa singularity.
double PathOffset(double x_m, double y_m, double curvature_per_m);

}  // namespace cyclops::perception
