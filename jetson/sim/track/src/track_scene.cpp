#include "cyclops/sim/track_scene.hpp"

#include <algorithm>
#include <cmath>

namespace cyclops::sim {

comms::viewer::SceneEntity TrackScene(const Track& track, double step_m) {
  comms::viewer::SceneEntity scene;
  scene.id = "track";
  for (const Road& road : track.roads()) {
    for (const Marking& marking : road.markings()) {
      comms::viewer::SceneLine line;
      // A dashed line is drawn whole, in a dimmer colour: the map is for finding the lanes.
      line.color = marking.dash_m > 0.0 ? comms::viewer::Rgba{0.85, 0.85, 0.6, 1.0}
                                        : comms::viewer::Rgba{0.95, 0.95, 0.95, 1.0};
      line.thickness_m = std::max(marking.width_m, 0.01);
      const auto steps = static_cast<int>(std::ceil(road.length_m() / step_m));
      for (int k = 0; k <= steps; ++k) {
        const Vec2 p = road.PointAt(std::min(road.length_m(), k * step_m), marking.offset_m);
        line.points.push_back({p.x_m, p.y_m});
      }
      scene.lines.push_back(std::move(line));
    }
  }
  return scene;
}

}  // namespace cyclops::sim
