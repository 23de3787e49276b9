#pragma once
// One complete `navbench eval` into a run directory (see RunDirectory.h):
// everything that can be checked is checked before the directory is touched
// (agent, options, dataset, scenes), so bad input never costs results.
// Shared by `navbench eval`, `navbench reproduce` and `navbench bench eval`.
#include "eval/Evaluator.h"
#include "eval/SimSettings.h"
#include "core/Progress.h"
#include "core/Protocol.h"
#include "metrics/Aggregate.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace navbench::eval {

struct EvalRunOptions {
  std::string agent;          ///< registered agent name
  std::string agent_config;   ///< YAML file of agent options, "" = defaults
  std::string episodes_dir;   ///< NRNS layout: DIR/{straight,curved}/test_*.json.gz
  std::string scenes_dir;     ///< where scene ids resolve
  std::string out;            ///< RUN_DIR
  int threads = 1;
  int batch = 1;              ///< episodes per worker in lockstep (see EvalRequest::batch)
  int compute_threads = 0;    ///< per worker; 0 = cores / threads (core/ThreadBudget.h)
  /// Where the agent is looked up; null = agents::AgentRegistry::builtin().
  /// The CLI passes its registry with every linked agent target.
  const agents::AgentRegistry* registry = nullptr;
  int limit = 0;              ///< at most this many episodes per split (0 = all)
  /// Actions before an episode ends. Recorded in config.yaml's protocol, so
  /// a resume must keep it; fewer than kMaxEpisodeSteps is a smoke test's
  /// knob, not the paper's protocol.
  int max_steps = kMaxEpisodeSteps;
  bool resume = false;
  int width = kProtocol.width;    ///< render size (the protocol's: 640x480)
  int height = kProtocol.height;
  std::string up = "y";       ///< scene files' up axis
  /// Sliding, actuation and pose noise (--sim-config); the defaults write
  /// nothing to config.yaml, so earlier run directories still resume.
  SimSettings sim_settings;
  Progress::Style progress = Progress::Style::Auto;
  bool fsync_each = true;     ///< fsync every record (see metrics::RunLog)
  /// Write RUN_DIR/trajectories/<path_type>_<difficulty>/<episode_id>.png for
  /// every episode this session runs (see EvalRequest::trajectories_dir).
  bool trajectories = false;
  /// Scenes shared with other runs of this process (null = load afresh).
  std::shared_ptr<SceneCache> cache;
  /// Several processes on one run (`eval --mpi`): this one is `rank` of
  /// `ranks`, and `barrier` returns once every rank has called it. The
  /// episodes left to run are dealt round-robin in dataset order; each rank
  /// appends to RUN_DIR/ranks/rank-<r>.jsonl, and rank 0 merges those into
  /// episodes.jsonl at the end (and at the start, from an interrupted run:
  /// so does a run without MPI). No barrier: one process, as before.
  struct Shard {
    int rank = 0;
    int ranks = 1;
    std::function<void()> barrier;
  } shard;
};

struct EvalRunOutcome {
  std::vector<metrics::EpisodeResult> records;  ///< every record in the run log
  std::vector<metrics::TableRow> table;         ///< aggregate of records
  EvalStats stats;                              ///< this session only
  size_t skipped = 0;                           ///< already finished (resume)
};

/// Episodes of `dir` (every split file present), the first `limit` of each
/// split when limit > 0, with scene paths resolved against `scenes_dir`.
/// Throws navbench::Error for a missing/invalid dataset or a scene that
/// cannot be found (naming the file, episode and scene id).
std::vector<EvalEpisode> loadEvalEpisodes(const std::string& episodes_dir, const std::string& scenes_dir,
                                          int limit);

/// Parses auto|live|log|quiet; throws navbench::Error otherwise.
Progress::Style parseProgressStyle(const std::string& text);

/// Moves the records of RUN_DIR/ranks/*.jsonl (ranks in order, each file in
/// its order) into RUN_DIR/episodes.jsonl, skipping keys it already holds,
/// then removes those files. Returns the records moved.
size_t mergeRankLogs(const std::filesystem::path& run_dir, bool fsync_each);

/// Runs the evaluation into options.out and writes config.yaml,
/// provenance.json, episodes.jsonl, summary.json, table.{md,csv,tex}
/// (with a shard: rank 0 writes all but its own rank log).
EvalRunOutcome runEvalToDirectory(const EvalRunOptions& options);

}  // namespace navbench::eval
