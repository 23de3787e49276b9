#pragma once
// A resumable pipeline of navbench commands (`reproduce --retrain`). Each
// stage is one command writing one directory; its manifest
// DIR/stages/<name>.json holds a key: FNV-1a over its command, its settings
// (generator versions, presets) and its inputs' keys. So a changed input
// changes the key of exactly the stages downstream of it.
//   - A stage whose manifest says done with the current key is skipped.
//   - A stage whose manifest says running with the current key was killed:
//     its command reruns with `resume_args` and continues at epoch or
//     episode level (the trainers and evaluators resume); one that sets
//     `restart_when_killed` (the generators: fast, and they write whole
//     directories) runs afresh.
//   - Any other key: the output is removed and the stage runs afresh (the
//     plan says "redo" where an old output will go).
// DIR/pipeline.json records every stage's key, inputs, attempts and wall
// time, and the revision. DIR/logs/<name>.log keeps each command's output.
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace navbench::app {

struct Stage {
  std::string name;                                    ///< its id (a file name)
  std::string summary;                                 ///< one line for the plan
  std::vector<std::string> inputs;                     ///< earlier stages whose outputs it reads
  std::vector<std::string> command;                    ///< the program's arguments (the program is the pipeline's)
  std::vector<std::string> resume_args;                ///< appended when a killed attempt is continued
  /// Appended but not hashed: what changes how fast, not what (threads,
  /// batch, progress style), so a resume on another machine keeps its keys.
  std::vector<std::string> runtime_args;
  nlohmann::json settings = nlohmann::json::object();  ///< what else decides its output
  std::string output;                                  ///< the directory it writes, removed when its key changes
  std::function<void()> before;                        ///< runs before the command (may be empty)
  double estimate_s = 0;                               ///< on the reference machine (2 cores)
  bool restart_when_killed = false;
  /// Runs under PipelineOptions::launcher with `--mpi` appended when one is
  /// given (evaluations and episode generation: their output is the same on
  /// any number of ranks, so the key ignores it).
  bool shards = false;
};

struct PipelineOptions {
  std::string dir;      ///< holds stages/, logs/, pipeline.json; commands run in it
  std::string program;  ///< what every stage's command runs (navbench itself)
  std::string label = "pipeline";
  bool plan_only = false;  ///< print the plan, run nothing
  /// Words that start a sharding stage's command, e.g. {"mpirun", "-n", "4"}
  /// (empty: every stage is one process).
  std::vector<std::string> launcher;
  nlohmann::json provenance = nlohmann::json::object();  ///< recorded in pipeline.json
};

enum class StageState { Done, Resume, Fresh };

/// The stages' keys, in order. Throws navbench::Error naming a stage whose
/// input is unknown or listed later, or a repeated name.
std::vector<std::string> stageKeys(const std::vector<Stage>& stages);

/// What a stage needs now, from its manifest and key.
StageState stageState(const std::string& dir, const Stage& stage, const std::string& key);

/// Prints the plan (every stage, whether it runs, its estimate), then runs
/// what is not done, in order. A failing command stops the pipeline with a
/// navbench::Error naming the stage and its log.
void runPipeline(const std::vector<Stage>& stages, const PipelineOptions& options);

/// Runs `program args...` (found on PATH when it has no slash) in `cwd`, its stdout and stderr copied line by
/// line to `log` and to our stderr behind `prefix()` (re-evaluated per line,
/// for the ETA); returns its exit status (128 + signal when killed). The
/// child dies with its parent.
int runLogged(const std::string& program, const std::vector<std::string>& args, const std::string& cwd,
              const std::string& log, const std::function<std::string()>& prefix);

}  // namespace navbench::app
