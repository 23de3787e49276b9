#pragma once
// A run directory, the complete record of one `navbench eval`:
//   config.yaml      what was run, resolved (agent + options, data, protocol)
//   provenance.json  git revision, library versions, host, CPU, seeds, command line
//   episodes.jsonl   one record per finished episode (metrics::RunLog)
//   summary.json     aggregate per split and the averages
//   table.md/.csv/.tex  the paper's Table 1 layout for this run
// A run directory is never silently overwritten: a new run needs an empty or
// missing directory, --resume needs the same config.yaml.
#include "core/Protocol.h"
#include "metrics/Aggregate.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace navbench::eval {

struct EvalStats;

/// What a session records in provenance.json beside the process's own
/// provenance (revision, libraries, host, command line, time).
/// A model file an agent's options named.
struct ModelFileRecord {
  std::string path;     ///< absolute
  std::size_t bytes = 0;
  std::string fnv1a64;  ///< 16 hex digits of the FNV-1a 64 hash of the bytes
};

struct SessionProvenance {
  std::string agent;                      ///< registered agent name
  int threads = 1;                        ///< worker threads of this session
  int batch = 1;                          ///< episodes per worker in lockstep
  int ranks = 1;                          ///< MPI processes sharing the run (eval --mpi)
  std::vector<ModelFileRecord> model_files;  ///< every model file the agent loaded
  std::size_t episodes_total = 0;         ///< episodes of the run, finished or not
  std::size_t episodes_already_done = 0;  ///< found finished in the run log (resume)
  std::string episode_seed;               ///< how per-episode agent seeds are derived
  std::optional<std::int64_t> agent_seed;         ///< the agent's "seed" option, when set
  /// First line of the dataset's COMPLETE stamp (preset and seed of a
  /// generated dataset), when it has one.
  std::optional<std::string> dataset_generation;
  /// The non-default sim settings (sliding, actuation and pose noise) as
  /// config.yaml's `sim_settings` holds them, in JSON; none for the defaults.
  std::optional<std::string> sim_settings_json;
};

/// This process's provenance as a JSON object (navbench version, git
/// revision, library versions, host, CPU, command line, UTC time): what
/// provenance.json and model manifests record.
std::string processProvenanceJson();

class RunDirectory {
 public:
  /// Prepares `dir` for a run whose resolved configuration is `config_yaml`
  /// (YAML text of a mapping, written verbatim as config.yaml).
  /// Without `resume`: `dir` must be missing or empty (else navbench::Error
  /// saying to pass --resume or pick another directory); it is created and
  /// config.yaml written. With `resume`: an existing config.yaml must match
  /// `config_yaml` except for the keys in kVolatileKeys (e.g. threads), else
  /// navbench::Error naming the first differing key; a missing or empty
  /// directory just starts fresh.
  RunDirectory(std::filesystem::path dir, const std::string& config_yaml, bool resume);

  const std::filesystem::path& path() const { return dir_; }
  /// True when resume found an existing run to continue.
  bool resumed() const { return resumed_; }

  /// Writes provenance.json: the process's provenance (navbench version, git
  /// revision asked of git at run time or else the configure-time one,
  /// library versions, host, CPU model, core count, command line, UTC time)
  /// followed by `session`. On resume the earlier provenance is kept and this
  /// session is appended under "resumed_sessions".
  void writeProvenance(const SessionProvenance& session) const;
  /// On resume: throws navbench::Error naming the file when a model file the
  /// run began with has other bytes now (the records so far are another
  /// model's: continuing would mix two models in one row). A file the first
  /// session did not record, or a run from before model files were
  /// recorded, passes.
  void checkModelFilesUnchanged(const std::vector<ModelFileRecord>& now) const;
  /// Adds the figures of the finished session (renderer backend, episodes and
  /// steps run, wall, scene-load and agent seconds) to its provenance entry; a
  /// sharded run's `stats` are every rank's together, and `per_rank` each
  /// rank's alone (listed when not empty).
  void updateProvenance(const EvalStats& stats, const std::vector<EvalStats>& per_rank = {}) const;
  /// A rank's session figures, RUN_DIR/ranks/rank-<r>.stats.json: the ranks
  /// of a sharded run share files, not MPI calls. take() reads and removes
  /// it (navbench::Error naming the file when missing or malformed).
  void putRankStats(int rank, const EvalStats& stats) const;
  EvalStats takeRankStats(int rank) const;

  /// Writes `name` inside the directory atomically (temp file + rename), so a
  /// kill never leaves a half-written summary or table.
  void writeFile(const std::string& name, const std::string& text) const;

  /// Keys of config.yaml that may differ on resume: they do not change results.
  static const char* const kVolatileKeys[];

 private:
  std::filesystem::path dir_;
  bool resumed_ = false;
};

/// File name of the resolved configuration inside a run directory.
inline constexpr const char* kRunConfigFileName = "config.yaml";

/// What a run directory's config.yaml says was run.
struct RunConfig {
  std::string agent;  ///< registered agent name
  /// The agent's resolved options (`agent_options`): scalars as their text,
  /// sequences and mappings as one-line YAML.
  std::map<std::string, std::string> agent_options;
  bool uses_pose = false;  ///< `uses_pose: true`: the agent read the true pose (tables mark it with a dagger)
  bool privileged = false;  ///< `privileged: true`: it read ground truth (tables mark it with a double dagger)
  /// `table_columns`: Table 2's module columns as the agent labelled them
  /// (AgentInfo::table_columns; "mpm", "waynet", "llw"); empty when it has none.
  std::map<std::string, std::string> table_columns;
  /// `sim_label`: the non-default sim settings it ran under ("" = defaults).
  std::string sim_label;
  /// `protocol.max_steps`: the episodes' action budget.
  int max_steps = kMaxEpisodeSteps;
};

/// A table row's agent label for a run: the agent, "(sim label)" when its
/// sim settings are not the defaults, "(max N steps)" when its budget is not
/// kMaxEpisodeSteps, then the pose and privileged marks.
std::string rowLabel(const std::string& agent, const RunConfig& config);

/// Reads RUN_DIR/config.yaml. Throws navbench::Error naming the file when it
/// is missing, not YAML, not a mapping, or lacks a string `agent` or an
/// `agent_options` mapping (null counts as no options).
RunConfig readRunConfig(const std::filesystem::path& run_dir);


/// Writes table.md, table.csv and table.tex of `rows` into `dir`, atomically.
void writeTables(const std::filesystem::path& dir, const std::vector<metrics::TableRow>& rows);

}  // namespace navbench::eval
