// Dataset checks that need a scene: start and goal must be navigable.
#include "episodes/Dataset.h"
#include "nav/NavigableSpace.h"
#include "core/Error.h"

#include <cmath>

namespace navbench::episodes {

namespace {

void checkPoint(const std::array<double, 3>& p, const nav::NavigableSpace& space, const std::string& file,
                const Episode& e, const char* field, float tolerance) {
  const Eigen::Vector3f v(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]));
  if (space.isNavigable(v)) return;
  const auto snapped = space.snap(v, tolerance);
  // Snapping may pick another level: the point must also lie on that floor.
  if (snapped && std::fabs(snapped->y() - v.y()) <= space.config().vertical_tolerance) return;
  if (snapped) {
    fail("{}: episode '{}': field '{}' [{}, {}, {}] is not navigable: the nearest navigable floor "
         "within {} m is at height {:.3f} (scene '{}')",
         file, e.episode_id, field, p[0], p[1], p[2], tolerance, snapped->y(), e.scene_id);
  }
  fail("{}: episode '{}': field '{}' [{}, {}, {}] is not navigable: no navigable point within {} m "
       "(scene '{}')",
       file, e.episode_id, field, p[0], p[1], p[2], tolerance, e.scene_id);
}

}  // namespace

void validateNavigable(const std::vector<Episode>& episodes, const nav::NavigableSpace& space,
                       const std::string& file, float tolerance) {
  for (const Episode& e : episodes) {
    checkPoint(e.start.position, space, file, e, "start_position", tolerance);
    checkPoint(e.goal.position, space, file, e, "goals[0].position", tolerance);
  }
}

}  // namespace navbench::episodes
