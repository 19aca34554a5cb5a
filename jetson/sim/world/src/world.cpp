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

void AppendEdges(const Box2& box, std::vector<Segment2>& out) {
  const auto c = box.Corners();
  for (std::size_t k = 0; k < c.size(); ++k) {
    out.push_back({c[k], c[(k + 1) % c.size()]});
  }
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

SceneBox ObstacleSceneBox(const StaticObstacle& obstacle) {
  const Box2& f = obstacle.footprint;
  return {f.centre, f.heading_rad, f.length_m, f.width_m, 0.0, obstacle.height_m, kObstacleLevelDn};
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
    obstacles_.clear();
    AppendSeenBy(i, obstacles_);
    trucks_[i]->Step(kStepUs, obstacles_);
  }
  clock_.Advance(kStepUs);
}

void World::AppendSeenBy(std::size_t i, std::vector<Segment2>& out) const {
  for (std::size_t j = 0; j < trucks_.size(); ++j) {
    if (j != i) {
      trucks_[j]->AppendOutline(out);
    }
  }
  const SimTruck& self = *trucks_[i];
  AppendEdges(self.body().TrailerBox(self.state()), out);
  out.insert(out.end(), static_outlines_.begin(), static_outlines_.end());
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

std::size_t World::AddObstacle(const Box2& footprint, double height_m) {
  static_obstacles_.push_back({footprint, height_m, true});
  RebuildObstacleOutlines();
  return static_obstacles_.size() - 1;
}

void World::SetObstacleActive(std::size_t k, bool active) {
  StaticObstacle& obstacle = static_obstacles_.at(k);
  // A scenario may switch every obstacle at every step; only a change costs a rebuild.
  if (obstacle.active != active) {
    obstacle.active = active;
    RebuildObstacleOutlines();
  }
}

void World::RebuildObstacleOutlines() {
  static_outlines_.clear();
  for (const StaticObstacle& obstacle : static_obstacles_) {
    if (obstacle.active) {
      AppendEdges(obstacle.footprint, static_outlines_);
    }
  }
}

std::vector<Box2> World::ActiveObstacles() const {
  std::vector<Box2> out;
  for (const StaticObstacle& obstacle : static_obstacles_) {
    if (obstacle.active) {
      out.push_back(obstacle.footprint);
    }
  }
  return out;
}

void World::AppendObstacleSceneBoxes(std::vector<SceneBox>& out) const {
  for (const StaticObstacle& obstacle : static_obstacles_) {
    if (obstacle.active) {
      out.push_back(ObstacleSceneBox(obstacle));
    }
  }
}

std::vector<std::size_t> World::ObstacleCollisions() const {
  std::vector<std::size_t> hits;
  for (std::size_t i = 0; i < trucks_.size(); ++i) {
    const SimTruck& t = *trucks_[i];
    const Box2 bodies[] = {t.body().TractorBox(t.state()), t.body().TrailerBox(t.state())};
    const bool touching = std::any_of(
        static_obstacles_.begin(), static_obstacles_.end(), [&](const StaticObstacle& o) {
          return o.active && (Overlap(bodies[0], o.footprint) || Overlap(bodies[1], o.footprint));
        });
    if (touching) {
      hits.push_back(i);
    }
  }
  return hits;
}

}  // namespace cyclops::sim
