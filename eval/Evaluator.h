#pragma once
// The evaluator: runs one agent through a list of episodes under the NRNS
// image-goal protocol and hands back one metrics::EpisodeResult per episode.
//
// Protocol: the agent is reset with the goal RGB-D (rendered at the goal
// pose) and its per-episode seed, then acts once per observation; the episode
// ends when it calls STOP or after max_steps actions. Success iff it called
// STOP within 1.0 m (3-D Euclidean) of the goal; SPL = S * l / max(l, p)
// (metrics/Spl.h).
//
// Threads and batches: K workers, each running B episodes in lockstep, one
// Simulator (own EGL context) and one agent state per episode slot; the
// agent's model is loaded once and shared by all workers, and each step asks
// it for the B actions of a worker in one call (agents::AgentModel). Every
// scene is loaded once, lazily, and its Scene, CollisionWorld, NavigableSpace
// and Geodesic are shared read-only. Seeds come from episode ids, never from
// the order, slot or batch episodes run in, so results do not depend on K or
// B (for agents deterministic per episode); records arrive in completion
// order.
#include "agents/AgentRegistry.h"
#include "core/Protocol.h"
#include "episodes/Episode.h"
#include "metrics/EpisodeResult.h"
#include "scenes/MeshLoader.h"
#include "sim/Simulator.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace navbench::eval {

class SceneCache;

/// One episode to run, with the scene file its scene_id resolved to.
struct EvalEpisode {
  episodes::Episode episode;
  std::string scene_path;  ///< resolved scene file
};

/// What to run and how.
struct EvalRequest {
  std::vector<EvalEpisode> episodes;
  int threads = 1;        ///< worker threads (K >= 1)
  int batch = 1;          ///< episodes per worker in lockstep (B >= 1)
  /// Compute threads per worker (rasterizer, later torch intra-op); 0 =
  /// cores / K (core/ThreadBudget.h).
  int compute_threads = 0;
  int max_steps = kMaxEpisodeSteps;  ///< an episode ends after this many actions
  /// Simulator settings (camera 640x480 HFOV 120 by default; agent 1.5 m x
  /// 0.1 m; sliding, no actuation noise). Actuation noise is seeded per episode.
  sim::SimulatorConfig sim;
  /// Odometry noise of the pose that uses_pose agents read (off: the true pose).
  sim::PoseNoise pose_noise;
  scenes::UpAxis up = scenes::UpAxis::Y;  ///< up axis of the scene files
  /// Load every scene before the clock starts (benchmarks): wall_seconds
  /// then covers episodes only.
  bool preload_scenes = false;
  /// Render RGB and depth every step even when the agent declares it reads
  /// neither (benchmarks of the visual pipeline); results are unchanged.
  bool render_all_sensors = false;
  /// Scenes already loaded by an earlier run in this process (reproduce runs
  /// several agents on the same scenes); null = a fresh cache.
  std::shared_ptr<SceneCache> cache;
  /// When not empty: a top-down trajectory picture of every episode run (not
  /// of invalid ones) is written to DIR/<path_type>_<difficulty>/<episode_id>.png
  /// (eval/TrajectoryPicture.h). Empty = off, at no cost.
  std::string trajectories_dir;
  /// Called from worker threads (serialise inside) as each episode finishes,
  /// in completion order. Exceptions thrown here stop the run and are
  /// rethrown by run().
  std::function<void(const metrics::EpisodeResult&)> on_result;
};

/// Figures of a finished run.
struct EvalStats {
  size_t episodes = 0;     ///< episodes run by this call
  long long steps = 0;     ///< actions taken over those episodes
  double wall_seconds = 0.0;   ///< episodes (and scene loads unless preloaded)
  double scene_load_seconds = 0.0;  ///< summed over scenes (load + navmesh + geodesic)
  std::string renderer;    ///< renderer backend of a worker, "" when not rendering
  int workers = 0;         ///< worker threads used
  int compute_threads_per_worker = 0;  ///< per the thread budget
  double agent_seconds = 0.0;  ///< inside the agents' actBatch, summed over workers (rendering and motion excluded)
};

/// Per-episode agent seed: a hash of the episode's identity (path type,
/// difficulty, scene id, episode id), independent of order and thread count.
uint64_t episodeSeed(const episodes::Episode& episode);

/// Runs `agent` on every episode of `request`. Agent exceptions become
/// AgentError records; an episode the simulator cannot run (start off the
/// map, NaN pose) becomes an InvalidEpisode record. A scene that cannot be
/// loaded throws navbench::Error (after the workers stop).
EvalStats runEvaluation(const agents::AgentSpec& agent, const EvalRequest& request);

}  // namespace navbench::eval
