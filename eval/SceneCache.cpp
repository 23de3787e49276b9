#include "eval/SceneCache.h"

#include "core/Error.h"

#include <chrono>

namespace navbench::eval {

std::string navigableCachePath(const std::string& scene_path) { return scene_path + ".navmap"; }

std::shared_ptr<const SceneResources> SceneCache::get(const std::string& path) {
  std::shared_future<std::shared_ptr<const SceneResources>> future;
  std::promise<std::shared_ptr<const SceneResources>> promise;
  bool mine = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(path);
    if (it == entries_.end()) {
      future = promise.get_future().share();
      entries_.emplace(path, future);
      mine = true;
    } else {
      future = it->second;
    }
  }
  if (mine) {
    // Load outside the lock so other scenes load in parallel.
    try {
      auto res = load(path);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        load_seconds_ += res->load_seconds;
      }
      promise.set_value(std::move(res));
    } catch (...) {
      promise.set_exception(std::current_exception());
    }
  }
  return future.get();
}

double SceneCache::loadSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return load_seconds_;
}

std::shared_ptr<const SceneResources> SceneCache::load(const std::string& path) const {
  const auto t0 = std::chrono::steady_clock::now();
  auto res = std::make_shared<SceneResources>();
  res->path = path;
  res->scene = std::make_shared<const sim::Scene>(scenes::loadScene(path, up_));
  res->collision = std::make_shared<const sim::CollisionWorld>(*res->scene, agent_);
  nav::NavigableConfig nav;
  nav.agent = agent_;
  // The navigable map is cached beside the scene; a stale or unwritable cache
  // is rebuilt in memory.
  res->space = nav::NavigableSpace::loadOrBuild(*res->scene, navigableCachePath(path), nav);
  res->geodesic = std::make_shared<const nav::Geodesic>(res->space);
  res->load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace navbench::eval
