#pragma once
// A set of point-click demonstrations: trajectory k explores scene k mod N
// from a seeded start with expert seed mix(seed, k); trajectories run on
// `threads` workers (each with its own simulator) and the files are the same
// for any thread count. manifest.json is written last: a set with one is
// complete.
#include "demos/ClickExpert.h"
#include "demos/Trajectory.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"

#include <nlohmann/json.hpp>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace navbench::demos {

/// One train home, loaded by the caller.
struct DemoScene {
  std::string id;    ///< file name, e.g. "train_003.glb"
  std::string hash;  ///< FNV-1a 64 of the file's bytes
  std::shared_ptr<const sim::Scene> scene;
  std::shared_ptr<const sim::CollisionWorld> collision;
  std::shared_ptr<const nav::NavigableSpace> space;     ///< the body's (coverage)
  std::shared_ptr<const nav::Geodesic> planning;        ///< built with ExpertConfig::planning_radius
  std::function<std::string(const Eigen::Vector3f&)> room_of;  ///< room label, may be empty
};

struct DemoPreset {
  std::string name;
  int trajectories = 0;
  int scenes = 0;          ///< homes used (the first N given); 0 = all
  int max_decisions = 0;   ///< per trajectory; 0 = until explored or 500 actions
};

/// "quick": 6 trajectories of at most 100 decisions in 3 homes; "paper":
/// 117 trajectories over every home given (LAVN's size). Throws
/// navbench::Error naming the preset otherwise.
DemoPreset demoPreset(const std::string& name);

struct DemoRequest {
  std::string out;      ///< directory, created
  DemoPreset preset;
  uint64_t seed = 0;
  int threads = 0;      ///< 0 = one per core
  int width = 160;      ///< depth render size of the expert (clicks are at 640x480)
  int height = 120;
  ExpertConfig expert;
};

struct DemoSummary {
  int trajectories = 0;
  long long decisions = 0;
  long long actions = 0;
  double seconds = 0.0;
};

/// Generates the set into request.out; throws navbench::Error for no scene,
/// an unwritable directory or a scene the expert cannot start in.
DemoSummary generateDemos(const std::vector<DemoScene>& scenes, const DemoRequest& request);

/// Starts writing a set into `out`: creates it and removes its manifest (a
/// set is incomplete until the manifest is rewritten). Returns how many of
/// `all` the set uses: the first `cap`, or all of them when cap <= 0. Throws
/// navbench::Error for no scene (`what` names the set's kind) or a directory
/// that cannot be made.
size_t beginSet(const std::vector<DemoScene>& all, int cap, const std::string& out, const char* what);

/// Finishes a set: `manifest` (the generator's own keys) gains "scenes" (id
/// -> hash of the first `scenes` homes), "trajectories" (`files`),
/// "decisions" and "actions", and is written last, atomically.
void finishSet(nlohmann::ordered_json manifest, const std::vector<DemoScene>& all, size_t scenes,
               const std::vector<std::string>& files, long long decisions, long long actions,
               const std::string& out);

/// The trajectory files of a complete set (manifest.json present), in order.
/// Throws navbench::Error naming the directory when it is not one.
std::vector<std::string> demoFiles(const std::string& dir);

/// The click frame's size {width, height} recorded in the set's manifest
/// (640x480 for sets written before it was recorded). Throws like demoFiles.
std::array<int, 2> demoClickSize(const std::string& dir);

}  // namespace navbench::demos
