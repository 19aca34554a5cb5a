#include "cyclops/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cyclops::sim {
namespace {

// The extent of a box's corners along an axis.
std::pair<double, double> Extent(const std::array<Vec2, 4>& corners, Vec2 axis) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Vec2& c : corners) {
    const double p = c.Dot(axis);
    lo = std::min(lo, p);
    hi = std::max(hi, p);
  }
  return {lo, hi};
}

}  // namespace

bool Overlap(const Box2& a, const Box2& b) {
  const auto ca = a.Corners();
  const auto cb = b.Corners();
  for (const double heading : {a.heading_rad, b.heading_rad}) {
    for (const Vec2 axis : {UnitVector(heading), LeftNormal(heading)}) {
      const auto [alo, ahi] = Extent(ca, axis);
      const auto [blo, bhi] = Extent(cb, axis);
      if (ahi < blo || bhi < alo) {
        return false;
      }
    }
  }
  return true;
}

World::World(Track track, const std::vector<TruckSpec>& trucks, std::uint64_t seed)
    : track_(std::move(track)) {
  for (std::size_t i = 0; i < trucks.size(); ++i) {
    // Each truck's random streams follow from the world seed and its place, so adding a truck
    // does not change the others'.
    trucks_.push_back(std::make_unique<SimTruck>(trucks[i], clock_, seed * 1'000'003u + i));
  }
}

void World::Step() {
  for (std::size_t i = 0; i < trucks_.size(); ++i) {
    // A truck's lidar sees every other truck and its own trailer (it sits in its own cabin).
    obstacles_.clear();
    for (std::size_t j = 0; j < trucks_.size(); ++j) {
      if (j != i) {
        trucks_[j]->AppendOutline(obstacles_);
      }
    }
    const SimTruck& self = *trucks_[i];
    const auto trailer = self.body().TrailerBox(self.state()).Corners();
    for (std::size_t k = 0; k < trailer.size(); ++k) {
      obstacles_.push_back({trailer[k], trailer[(k + 1) % trailer.size()]});
    }
    trucks_[i]->Step(kStepUs, obstacles_);
  }
  clock_.Advance(kStepUs);
}

std::vector<std::pair<std::size_t, std::size_t>> World::Collisions() const {
  std::vector<std::pair<std::size_t, std::size_t>> hits;
  for (std::size_t i = 0; i < trucks_.size(); ++i) {
    for (std::size_t j = i + 1; j < trucks_.size(); ++j) {
      const SimTruck& a = *trucks_[i];
      const SimTruck& b = *trucks_[j];
      const Box2 boxes_a[] = {a.body().TractorBox(a.state()), a.body().TrailerBox(a.state())};
      const Box2 boxes_b[] = {b.body().TractorBox(b.state()), b.body().TrailerBox(b.state())};
      bool touching = false;
      for (const Box2& x : boxes_a) {
        for (const Box2& y : boxes_b) {
          touching = touching || Overlap(x, y);
        }
      }
      if (touching) {
        hits.emplace_back(i, j);
      }
    }
  }
  return hits;
}

}  // namespace cyclops::sim
