#pragma once
// The data a preset needs, generated when missing: the built-in `test` scene
// set and an episode dataset of the preset (quick | medium | paper). Reused when
// already there, so reproduce and bench runs only generate once.
//   DATA/scenes/test_00.glb ...          (scenes::generateSceneSet)
//   DATA/episodes/<preset>-s<seed>-n<scenes>/{straight,curved}/test_*.json.gz
#include "episodes/EpisodeGenerator.h"
#include "eval/SceneCache.h"

#include <cstdint>
#include <memory>
#include <string>

namespace navbench::eval {

struct BenchmarkDataRequest {
  std::string data_dir;     ///< where scenes/ and episodes/ live
  std::string preset = "quick";
  int scene_count = -1;     ///< homes of the test set (-1 = all 14)
  uint64_t seed = 0;        ///< episode generation seed
  int threads = 1;
  bool quiet = false;       ///< no progress lines on stderr
  /// Under MPI: rank 0 makes the homes while the others wait, then every rank
  /// generates episodes in its own homes and rank 0 writes the dataset.
  /// Every rank returns once the data is there.
  episodes::GeneratorShard shard;
};

struct BenchmarkData {
  std::string scenes_dir;
  std::string episodes_dir;
  bool generated_scenes = false;    ///< some home was (re)generated
  bool generated_episodes = false;  ///< the dataset was generated now
};

/// Generates whatever is missing. `cache` (may be null) receives the scenes
/// loaded for episode generation so a following evaluation reuses them.
/// An interrupted generation leaves no partial dataset behind (it is written
/// to a temporary directory and renamed when complete).
BenchmarkData prepareBenchmarkData(const BenchmarkDataRequest& request,
                                   const std::shared_ptr<SceneCache>& cache);

}  // namespace navbench::eval
