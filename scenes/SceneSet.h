#pragma once
// The built-in scene sets: `test` (14 homes, the size of the NRNS Gibson test
// split) and `train` (50 homes by default, more on request), with disjoint
// seeds. A set is generated into a directory as <name>.glb plus a
// <name>.json sidecar (seed, generator version, rooms with kind, footprint and
// a free standing position). Generation skips homes whose sidecar already
// matches seed + generator version, so "generate whatever is missing" is one
// call.
#include "scenes/HomeGenerator.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace navbench::scenes {

/// One home of a set.
struct SceneSetEntry {
  std::string name;  ///< "test_00".."test_13", "train_000"..
  uint64_t seed = 0;
};

/// Number of homes in `set` when no count is given: test 14, train 50.
int defaultSetSize(const std::string& set);
/// Most homes `set` may hold: test 14 (fixed split), train 10000.
int maxSetSize(const std::string& set);

/// The first `count` homes of `set` ("test" or "train"); count < 0 means the
/// default size. Throws navbench::Error for an unknown set or a count outside
/// [1, maxSetSize(set)].
std::vector<SceneSetEntry> sceneSet(const std::string& set, int count = -1);

/// What happened to one home in generateSceneSet().
struct GeneratedEntry {
  std::string name;
  std::string glb_path;
  bool skipped = false;     ///< sidecar already matched: nothing written
  size_t triangles = 0;     ///< 0 when skipped
  uint64_t glb_bytes = 0;   ///< file size on disk
  double seconds = 0;       ///< generation + export wall time
};

/// Called after each home: (homes done, total, what was done).
using SceneSetProgress = std::function<void(size_t, size_t, const GeneratedEntry&)>;

/// Generates the homes of `set` (see sceneSet()) into `out_dir` (created if
/// missing). Throws navbench::Error naming the directory/file when it cannot
/// be created or written.
std::vector<GeneratedEntry> generateSceneSet(const std::string& set, int count, const std::string& out_dir,
                                             const SceneSetProgress& progress = {});

/// The sidecar JSON text for a generated home (pretty-printed, stable key order).
std::string sidecarJson(const std::string& name, const Home& home);

/// A parsed sidecar.
struct SidecarRoom {
  std::string name;
  std::string kind;                 ///< roomKindName()
  FloorRect footprint;              ///< interior floor, meters
  Eigen::Vector3f free_position = Eigen::Vector3f::Zero();  ///< meters, world
};
struct Sidecar {
  std::string name;
  uint64_t seed = 0;
  int generator_version = 0;
  float wall_height = 0;
  std::vector<SidecarRoom> rooms;
};

/// Reads a sidecar; throws navbench::Error naming the file and field when it
/// is missing or malformed.
Sidecar readSidecar(const std::string& path);

/// True when `json_path` is a readable sidecar for `seed` at the current
/// generator version and its .glb beside it exists and is not empty.
bool sidecarIsCurrent(const std::string& json_path, uint64_t seed);

}  // namespace navbench::scenes
