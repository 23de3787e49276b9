// `navbench eval --agent NAME [--agent-config FILE] --episodes DIR --scenes DIR
//  --out RUN_DIR [--threads K] [--batch B] [--limit N] [--resume] [--trajectories] [--sim-config FILE] [--mpi]`:
// runs one agent
// through an episode dataset under the NRNS protocol into a run directory
// (with --mpi under `mpirun -np N`: shared by N ranks, rank 0 merging).
#include "apps/AgentCatalog.h"
#include "apps/Commands.h"
#include "apps/Mpi.h"
#include "core/ParallelFor.h"
#include "eval/EvalRun.h"
#include "metrics/Summary.h"
#include "metrics/Table.h"
#include "core/Error.h"

#include <cstdio>
#include <memory>

namespace navbench::app {

using namespace navbench::eval;  // the evaluator library serves every command

void registerEvalCommand(CLI::App& app) {
  auto opts = std::make_shared<EvalRunOptions>();
  auto progress = std::make_shared<std::string>("auto");
  auto json = std::make_shared<bool>(false);
  auto mpi = std::make_shared<bool>(false);
  auto simConfig = std::make_shared<std::string>();
  opts->threads = hardwareThreads();
  opts->registry = &agentCatalog();
  CLI::App* cmd = app.add_subcommand("eval", "run an agent through an episode dataset into a run directory");
  cmd->add_option("--agent", opts->agent, "registered agent name (random, oracle, ...)")->required();
  cmd->add_option("--agent-config", opts->agent_config, "YAML file of agent options");
  cmd->add_option("--episodes", opts->episodes_dir, "episode dataset dir (NRNS layout)")->required();
  cmd->add_option("--scenes", opts->scenes_dir, "directory the episodes' scene ids resolve in")->required();
  cmd->add_option("--out", opts->out, "run directory (must be new or empty unless --resume)")->required();
  cmd->add_option("--threads", opts->threads, "worker threads, each with its own simulator")
      ->capture_default_str();
  cmd->add_option("--batch", opts->batch, "episodes per worker run in lockstep; the agent acts on all at once")
      ->capture_default_str();
  cmd->add_option("--compute-threads", opts->compute_threads,
                  "compute threads per worker (rasterizer); 0 = cores / --threads")
      ->capture_default_str();
  cmd->add_option("--limit", opts->limit, "at most N episodes per split (0 = all)")->capture_default_str();
  cmd->add_option("--max-steps", opts->max_steps, "actions before an episode ends (NRNS: 500; fewer: a smoke test)")
      ->capture_default_str();
  cmd->add_flag("--resume", opts->resume, "continue RUN_DIR, skipping finished episodes");
  cmd->add_flag("--trajectories", opts->trajectories,
                "write a top-down picture of each episode run to RUN_DIR/trajectories/<split>/<id>.png");
  cmd->add_option("--width", opts->width, "render width in pixels (NRNS: 640)")->capture_default_str();
  cmd->add_option("--height", opts->height, "render height in pixels (NRNS: 480)")->capture_default_str();
  cmd->add_option("--up", opts->up, "up axis of the scene files: y or z")->capture_default_str();
  cmd->add_option("--progress", *progress, "auto (live on a terminal), live, log or quiet")
      ->capture_default_str();
  cmd->add_option("--sim-config", *simConfig,
                  "YAML of sliding, actuation noise and pose noise (eval/SimSettings.h; configs/sim/)");
  cmd->add_flag("--json", *json, "print summary.json instead of the table");
  cmd->add_flag("--mpi", *mpi, "under mpirun: the ranks share the episodes; rank 0 merges and prints the table");
  cmd->callback([opts, progress, json, mpi, simConfig] { runOnRanks(*mpi, [&] {
    opts->progress = parseProgressStyle(*progress);
    if (!simConfig->empty()) opts->sim_settings = readSimSettings(*simConfig);
    if (*mpi) opts->shard = mpiShard();
    const EvalRunOutcome outcome = runEvalToDirectory(*opts);
    if (opts->shard.rank != 0) return;  // rank 0 speaks for the run
    if (*json) {
      std::printf("%s", metrics::summaryJson(outcome.records).c_str());
    } else {
      std::printf("%s", metrics::formatTable(outcome.table, metrics::TableFormat::Markdown).c_str());
    }
    std::fflush(stdout);
  }); });
}

}  // namespace navbench::app
