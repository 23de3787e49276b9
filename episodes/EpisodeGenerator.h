#pragma once
// Image-goal episodes made the way NRNS made its Gibson test set
// (generate_test_instances.py):
//  1. a start and a goal point, both navigable, on islands of radius >= 1.5 m,
//     at most 0.35 m apart in height, 1.5-10 m apart by geodesic distance
//     (up to 500 goal draws per start), and a start yaw drawn uniformly;
//  2. a shortest-path follower (goal radius 0.05 m, at most 500 actions)
//     driven from the start through the simulator; the goal pose is where it
//     ends, with the heading it arrives with; the pose after 10 of its actions
//     is a second, "easy" start;
//  3. each start whose geodesic distance to the goal pose is within 1.5-10 m
//     becomes an episode: straight iff geodesic/euclidean < 1.2 and the start
//     to goal heading change <= 35 deg, otherwise curved (the easy start is
//     kept only when it is straight); difficulty easy [1.5, 3), medium [3, 5),
//     hard [5, 10] by geodesic distance.
// Quotas per split are spread evenly over the scenes. Every random choice
// comes from per-scene std::mt19937_64 streams derived from the seed, so the
// same seed and scenes give the same episodes whatever the thread count.
#include "episodes/Episode.h"
#include "nav/Geodesic.h"
#include "nav/NavigableSpace.h"
#include "sim/CollisionWorld.h"
#include "sim/Scene.h"
#include "sim/Simulator.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace navbench::episodes {

/// Episodes wanted per split, indexed by Split::index().
using SplitQuotas = std::array<int, 6>;

/// NRNS protocol constants and generation limits.
struct GeneratorConfig {
  SplitQuotas quotas{10, 10, 10, 10, 10, 10};
  uint64_t seed = 0;
  ClassificationRules rules;
  float min_island_radius = 1.5f;  ///< meters, for start and goal
  float max_height_difference = 0.35f;  ///< meters between start and goal
  int goal_draws_per_start = 500;   ///< NRNS's get_next_point loop
  float follower_goal_radius = 0.05f;  ///< meters
  int max_follower_steps = 500;     ///< a follower run that needs more is discarded
  int easy_start_actions = 10;      ///< the easy start is the pose after this many actions
  sim::SimulatorConfig sim;         ///< motion only (render is forced off)
  /// A scene gives up on its remaining quota after this many start draws in
  /// a row produced no episode it still needed (its splits may be impossible
  /// there; other scenes then make up the difference).
  int max_fruitless_starts = 4000;
  int threads = 0;                  ///< scenes generated in parallel; 0 = hardware concurrency
};

/// `paper`: 1000 episodes per split, straight-hard 806 (NRNS's Gibson test
/// set); `medium`: 100 per split; `quick`: 10 per split. Throws
/// navbench::Error for other names.
SplitQuotas presetQuotas(const std::string& preset);

/// One scene ready for generation; all members are required.
struct GeneratorScene {
  std::string scene_id;  ///< written to the episodes (e.g. "test_03.glb")
  std::shared_ptr<const sim::Scene> scene;
  std::shared_ptr<const sim::CollisionWorld> collision;
  std::shared_ptr<const nav::Geodesic> geodesic;  ///< its space() is the scene's navigable space
};

/// What one follower run from a sampled start produced (before quotas).
struct PathSample {
  sim::Pose start;                  ///< sampled start (yaw uniform)
  Eigen::Vector3f target;           ///< the sampled goal point the follower was sent to
  sim::Pose goal;                   ///< where the follower stopped, arrival heading
  std::optional<sim::Pose> easy_start;  ///< pose after easy_start_actions actions
  int steps = 0;                    ///< follower actions taken
  /// Candidate episodes: the easy start first (if it qualified), then the
  /// sampled start; scene_id set, episode_id empty.
  std::vector<Episode> episodes;
};

/// Progress report: episodes accepted so far / wanted in total.
using GeneratorProgress = std::function<void(int done, int total)>;

/// Generation shared by processes (`episodes generate --mpi`): scene s runs
/// on rank s % ranks only, and after every pass over the scenes each rank's
/// results reach every other, so all ranks take the same redistribution
/// decisions and end with the same episodes as one process would.
struct GeneratorShard {
  int rank = 0;
  int ranks = 1;
  /// Every rank's `mine`, in rank order; called by all ranks together.
  std::function<std::vector<std::string>(const std::string& mine)> all_gather;
  /// Waits for every rank (for callers that hand work between ranks).
  std::function<void()> barrier;
  bool owns(size_t scene) const { return static_cast<int>(scene % static_cast<size_t>(ranks)) == rank; }
};

class EpisodeGenerator {
 public:
  explicit EpisodeGenerator(GeneratorConfig config);

  /// Generates the datasets over `scenes` (in this order; episode ids are
  /// "<scene stem>_<n>", numbered per split file as NRNS does). Throws
  /// navbench::Error when `scenes` is empty. When a split cannot be filled
  /// the result simply holds fewer episodes (see shortfall()). With a
  /// `shard`, only the scenes it owns need their members set (the others
  /// only scene_id); progress counts this rank's episodes.
  std::vector<Episode> generate(const std::vector<GeneratorScene>& scenes,
                                const GeneratorProgress& progress = {}, const GeneratorShard& shard = {});

  /// One NRNS build_single_path attempt on `scene`: draws a start, a goal,
  /// a yaw, runs the follower and classifies the starts. nullopt when the
  /// draw found no goal or the follower did not arrive within its step limit.
  /// `wanted` (optional) lets a caller skip the follower run when no split it
  /// could produce is wanted (the draws from `rng` are the same either way).
  std::optional<PathSample> samplePath(const GeneratorScene& scene, sim::Simulator& sim,
                                       std::mt19937_64& rng,
                                       const std::array<bool, 6>* wanted = nullptr) const;

  /// Episodes missing per split after the last generate() (0 = filled).
  const SplitQuotas& shortfall() const { return shortfall_; }
  const GeneratorConfig& config() const { return config_; }

 private:
  GeneratorConfig config_;
  SplitQuotas shortfall_{};
};

/// Checks one episode against the protocol on its scene: start and goal
/// navigable and on islands of radius >= min_island_radius, height difference
/// <= max_height_difference, length_shortest equal to the geodesic (within
/// 1 cm) and within [1.5, 10], and path type and difficulty as the rules say.
/// Returns "" when it holds, otherwise what is wrong.
std::string checkProtocol(const Episode& episode, const nav::Geodesic& geodesic,
                          const GeneratorConfig& config = {});

}  // namespace navbench::episodes
