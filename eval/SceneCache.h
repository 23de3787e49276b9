#pragma once
// Scenes of an evaluation, loaded once each, lazily, and shared read-only by
// every worker: the mesh, its collision world, its navigable space and its
// geodesic. The first worker to ask for a scene loads it; others asking for
// the same scene wait for that load instead of loading again.
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "scenes/MeshLoader.h"
#include "sim/CollisionWorld.h"
#include "sim/Scene.h"

#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace navbench::eval {

/// Everything immutable about one scene that an episode needs.
struct SceneResources {
  std::string path;
  std::shared_ptr<const sim::Scene> scene;
  std::shared_ptr<const sim::CollisionWorld> collision;
  std::shared_ptr<const nav::NavigableSpace> space;
  std::shared_ptr<const nav::Geodesic> geodesic;
  double load_seconds = 0.0;  ///< wall time to load and prepare all of the above
};

class SceneCache {
 public:
  SceneCache(scenes::UpAxis up, sim::AgentShape agent) : up_(up), agent_(agent) {}

  /// The resources of the scene file `path`, loading them on first use.
  /// Thread-safe. Throws navbench::Error (to every waiter) when the scene
  /// cannot be loaded.
  std::shared_ptr<const SceneResources> get(const std::string& path);

  /// Summed load time of every scene loaded so far, seconds.
  double loadSeconds() const;

 private:
  std::shared_ptr<const SceneResources> load(const std::string& path) const;

  scenes::UpAxis up_;
  sim::AgentShape agent_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_future<std::shared_ptr<const SceneResources>>> entries_;
  double load_seconds_ = 0.0;
};

/// Where the navigable-space cache of a scene file lives (beside the scene).
std::string navigableCachePath(const std::string& scene_path);

}  // namespace navbench::eval
