// `navbench reproduce --preset quick|medium|paper --out RUN_DIR [--resume] [--threads K]
//  [--trajectories]`:
// the main job. Generates what is missing (test homes, the preset's episodes),
// evaluates every registered agent into RUN_DIR/<agent>/ (each a complete
// eval run directory), writes RUN_DIR/table.{md,csv,tex} and prints the table.
// With --retrain it first trains every learned agent from scratch, as the
// resumable stages of apps/RetrainStages.h, and evaluates those models.
#include "eval/BenchmarkData.h"

#include "apps/RetrainStages.h"

#include "core/AtomicFile.h"
#include "apps/AgentCatalog.h"
#include "apps/Commands.h"
#include "apps/Mpi.h"
#include "core/ParallelFor.h"
#include "eval/EvalRun.h"
#include "eval/RunDirectory.h"
#include "episodes/EpisodeGenerator.h"
#include "metrics/PaperResults.h"
#include "metrics/Table.h"
#include "core/Error.h"
#include "core/PortablePath.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <memory>
#include <mutex>

namespace fs = std::filesystem;

namespace navbench::app {

using namespace navbench::eval;  // the evaluator library serves every command

namespace {

struct ReproduceOptions {
  std::string preset = "quick";
  std::string out;
  std::string data;  // default RUN_DIR/data
  bool resume = false;
  bool trajectories = false;  // each agent's eval writes trajectory pictures
  int threads = 1;
  int batch = 1;
  int compute_threads = 0;
  int scene_count = -1;
  uint64_t seed = 0;
  int width = 640;
  int height = 480;
  std::string progress = "auto";
  int table = 1;       ///< 1: every agent; 2: FeudalNav's 11 ablation rows
  std::string models;  ///< --models: a model directory or one laid out like models/ ("" = the shipped ones)
  int limit = 0;       ///< episodes per split (0 = the preset's all)
  int max_steps = kMaxEpisodeSteps;  ///< actions before an episode ends
  std::vector<std::string> agents;  ///< Table 1's agents (empty: configs/table1.yaml's); py:module:Class too
  bool mpi = false;                 ///< under mpirun: every run shared by the ranks (eval/EvalRun.h)
  std::string sim_config;           ///< --sim-config: sliding and noise for every run ("" = the defaults)
  SimSettings sim_settings;         ///< read from sim_config
  bool retrain = false;             ///< --retrain: the whole pipeline (apps/RetrainStages.h)
  std::string train_preset;         ///< --train-preset ("" = quick for --preset quick, else cpu)
  std::string table2_preset;        ///< --table2-preset ("" = medium for --preset paper, else --preset)
  int train_homes = 0;              ///< --train-homes (0 = the train preset's)
  long long ddppo_steps = 0;        ///< --ddppo-steps (0 = the train preset's)
  int train_epochs = 0;             ///< --train-epochs (0 = the train preset's)
  bool plan = false;                ///< --plan: print the retrain plan only
  std::string launcher;             ///< --launcher: what starts a retrain stage that shards, e.g. "mpirun -n 4"
};

/// One run of reproduce: an agent, its options file, its run directory name.
struct ReproduceRun {
  std::string agent, config, name;
};

/// The model an agent runs with under --models DIR (AgentInfo::default_model):
/// DIR itself when its manifest declares the agent's kind, else
/// DIR/<the shipped model's directory name>/ when that holds a model, else
/// "" (the shipped one).
std::string modelUnder(const std::string& dir, const agents::AgentInfo& info) {
  if (dir.empty() || info.default_model.empty()) return "";
  const fs::path own = fs::path(dir) / "model.json";
  if (fs::exists(own)) {
    std::ifstream in(own);
    const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
    if (!m.is_discarded() && m.is_object() && m.value("kind", std::string()) == info.model_kind)
      return fs::absolute(own).string();
  }
  const fs::path shipped = fs::path(dir) / pathName(fs::path(info.default_model).parent_path().string()) / "model.json";
  return fs::exists(shipped) ? fs::absolute(shipped).string() : "";
}

/// Table 1's rows: configs/table1.yaml's `agents` (a list of agent names).
std::vector<std::string> table1Agents() {
  const std::string path = NAVBENCH_SOURCE_DIR "/configs/table1.yaml";
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail("'{}': {}", path, e.what());
  }
  std::vector<std::string> agents;
  if (!root["agents"] || !root["agents"].IsSequence()) fail("'{}': 'agents' must be a list of agent names", path);
  for (const YAML::Node& a : root["agents"]) agents.push_back(a.as<std::string>());
  return agents;
}

/// The runs of a table. Each run's options file is written under
/// RUN_DIR/configs/ (with the model --models gives it). Table 1: the agents
/// asked for, or configs/table1.yaml's; Table 2: FeudalNav with each
/// configs/feudalnav/*.yaml, in the paper's order of their module columns.
std::vector<ReproduceRun> reproduceRuns(const ReproduceOptions& o, const fs::path& out) {
  const fs::path configs = out / "configs";
  fs::create_directories(configs);
  const agents::AgentRegistry& catalog = agentCatalog();
  auto config = [&](const std::string& agent, const std::string& name, const std::string& settings) {
    const agents::AgentInfo* info = catalog.find(agent);
    if (!info) catalog.resolve(agent);  // the unknown-agent error, before any run
    const std::string model = modelUnder(o.models, *info);
    if (settings.empty() && model.empty()) return std::string();
    const fs::path path = configs / (name + ".yaml");
    writeFileAtomic(path.string(), settings + (model.empty() ? "" : "model: " + model + "\n"));
    return path.string();
  };
  std::vector<ReproduceRun> runs;
  if (o.table == 1) {
    for (const std::string& agent : o.agents.empty() ? table1Agents() : o.agents) {
      std::string dir = agent;
      std::replace(dir.begin(), dir.end(), ':', '-');  // py:module:Class
      runs.push_back({agent, config(agent, dir, ""), dir});
    }
    return runs;
  }
  if (o.table != 2) fail("--table must be 1 or 2, got {}", o.table);
  const fs::path rows_dir = NAVBENCH_SOURCE_DIR "/configs/feudalnav";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(rows_dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  const std::vector<metrics::AblationRow> paper = metrics::paperAblationRows();
  const auto rank = [&](const fs::path& f) {
    const metrics::Ablation a = metrics::ablationOfColumns(catalog.resolveFile("feudalnav", f.string()).tableColumns());
    const auto it = std::find_if(paper.begin(), paper.end(), [&](const metrics::AblationRow& p) { return p.ablation == a; });
    return std::make_pair(it - paper.begin(), f.filename().string());
  };
  std::sort(files.begin(), files.end(), [&](const fs::path& a, const fs::path& b) { return rank(a) < rank(b); });
  for (const fs::path& f : files) {
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    const std::string name = "feudalnav-" + f.stem().string();
    runs.push_back({"feudalnav", config("feudalnav", name, text.str()), name});
  }
  return runs;
}

using Clock = std::chrono::steady_clock;

/// RUN_DIR, made by rank 0; a non-empty one only with --resume, so a new
/// run never mixes its records into an old one's.
void prepareRunDir(const ReproduceOptions& o, const fs::path& out, bool lead) {
  std::error_code ec;
  if (lead && !o.resume && fs::exists(out, ec) && !fs::is_empty(out, ec)) {
    fail("'{}' already holds results; pass --resume to continue it or choose another --out", out.string());
  }
  if (lead) fs::create_directories(out, ec);
  if (ec) fail("cannot create '{}': {}", out.string(), ec.message());
}

/// The test homes and the preset's episodes, generated where missing.
BenchmarkData prepareData(const ReproduceOptions& o, const fs::path& out, Progress::Style style,
                          const std::shared_ptr<SceneCache>& cache) {
  BenchmarkDataRequest dreq;
  dreq.data_dir = o.data.empty() ? (out / "data").string() : o.data;
  dreq.preset = o.preset;
  dreq.scene_count = o.scene_count;
  dreq.seed = o.seed;
  dreq.threads = o.threads;
  dreq.quiet = style == Progress::Style::Quiet;
  if (o.mpi) dreq.shard = mpiGeneratorShard();  // missing episodes are generated by every rank
  return prepareBenchmarkData(dreq, cache);
}

/// What every run of reproduce shares (the data, one scene cache, the ranks).
struct RunContext {
  const ReproduceOptions& o;
  fs::path out;
  BenchmarkData data;
  Progress::Style style;
  std::shared_ptr<SceneCache> cache;
  EvalRunOptions::Shard shard;
};

EvalRunOptions evalOptions(const RunContext& c, const ReproduceRun& run) {
  const ReproduceOptions& o = c.o;
  EvalRunOptions e;
  e.agent = run.agent;
  e.agent_config = run.config;
  e.limit = o.limit;
  e.max_steps = o.max_steps;
  e.registry = &agentCatalog();
  e.batch = o.batch;
  e.compute_threads = o.compute_threads;
  e.episodes_dir = c.data.episodes_dir;
  e.scenes_dir = c.data.scenes_dir;
  e.out = (c.out / run.name).string();
  e.threads = o.threads;
  e.resume = o.resume;
  e.trajectories = o.trajectories;
  e.width = o.width;
  e.height = o.height;
  e.progress = c.style;
  e.cache = c.cache;
  e.shard = c.shard;
  e.sim_settings = o.sim_settings;
  return e;
}

/// Every run's records, and on rank 0 Table 2's rows labelled by their modules.
struct ReproduceResults {
  std::vector<metrics::EpisodeResult> all;
  std::vector<metrics::AblationRow> ablation;
};

ReproduceResults runAll(const RunContext& c) {
  const bool lead = c.shard.rank == 0;
  ReproduceResults results;
  for (const ReproduceRun& run : reproduceRuns(c.o, c.out)) {
    const EvalRunOptions e = evalOptions(c, run);
    EvalRunOutcome r;
    try {
      r = runEvalToDirectory(e);
    } catch (const Error& err) {
      // A Table 2 row whose WayNet the model lacks is skipped, saying how to train it.
      if (c.o.table != 2) throw;
      std::fprintf(stderr, "navbench reproduce: skipping %s: %s\n", run.name.c_str(), err.what());
      continue;
    }
    results.all.insert(results.all.end(), r.records.begin(), r.records.end());
    if (!lead) continue;  // rank 0 speaks for the runs
    if (c.o.table == 2) {
      const eval::RunConfig config = eval::readRunConfig(e.out);
      for (auto& row : r.table)
        results.ablation.push_back({metrics::ablationOfColumns(config.table_columns), row});
    }
  }
  return results;
}

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Table 2: our rows written to RUN_DIR/table.{md,csv,tex}, printed with the
/// paper's rows beside them.
void printAblationTable(const ReproduceOptions& o, const fs::path& out, ReproduceResults& results,
                        Clock::time_point t0) {
  writeFileAtomic((out / "table.md").string(), metrics::formatAblationTable(results.ablation, metrics::TableFormat::Markdown));
  writeFileAtomic((out / "table.csv").string(), metrics::formatAblationTable(results.ablation, metrics::TableFormat::Csv));
  writeFileAtomic((out / "table.tex").string(), metrics::formatAblationTable(results.ablation, metrics::TableFormat::Latex));
  for (const auto& row : metrics::paperAblationRows()) results.ablation.push_back(row);
  const double seconds = secondsSince(t0);
  std::printf("%s", metrics::formatAblationTable(results.ablation, metrics::TableFormat::Markdown).c_str());
  std::printf("\nnavbench reproduce --table 2 --preset %s: %zu episode records, %.1f s; run dirs under %s\n",
              o.preset.c_str(), results.all.size(), seconds, out.string().c_str());
  std::fflush(stdout);
}

/// Table 1: our rows (pose-using agents marked) written to RUN_DIR/table.*,
/// printed with the paper's rows beside them.
void writeAndPrintTable(const ReproduceOptions& o, const fs::path& out, const ReproduceResults& results,
                        Clock::time_point t0) {
  auto rows = metrics::aggregate(results.all);
  for (auto& row : rows)
    if (const agents::AgentInfo* info = agentCatalog().find(row.agent)) {
      RunConfig config;
      config.uses_pose = info->uses_pose;
      config.privileged = info->privileged;
      config.sim_label = simSettingsLabel(o.sim_settings);
      config.max_steps = o.max_steps;
      row.agent = rowLabel(row.agent, config);
    }
  writeTables(out, rows);
  auto withPaper = rows;
  for (auto& r : metrics::paperTableRows(1)) withPaper.push_back(r);
  const double seconds = secondsSince(t0);
  std::printf("%s", metrics::formatTable(withPaper, metrics::TableFormat::Markdown).c_str());
  std::printf("\nnavbench reproduce --preset %s: %zu episode records, %.1f s; run dirs under %s\n",
              o.preset.c_str(), results.all.size(), seconds, out.string().c_str());
  std::fflush(stdout);
}

/// The path of the running executable (what every retrain stage runs).
std::string selfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) fail("cannot find the running executable (/proc/self/exe): {}", ec.message());
  return p.string();
}

/// `--retrain`: every stage from the train homes to the report, resumable.
void retrain(const ReproduceOptions& o) {
  if (o.out.empty()) fail("--out RUN_DIR is required");
  if (o.mpi) fail("--retrain runs its stages as processes of its own: give --launcher \"mpirun -n N\" (not --mpi) to "
                  "share its evaluations and episode generation over ranks");
  if (o.table != 1 || !o.agents.empty() || !o.models.empty() || !o.sim_config.empty() || !o.data.empty())
    fail("--retrain makes its own models, data and rows: --table, --agents, --models, --sim-config and --data do "
         "not apply");
  if (o.seed != 0 || o.scene_count != -1 || o.width != 640 || o.height != 480 || o.trajectories || o.compute_threads != 0)
    fail("--retrain evaluates on the protocol's 640x480 camera and the preset's seed-0 episodes in all 14 test homes: "
         "--seed, --scene-count, --width, --height, --trajectories and --compute-threads do not apply");
  RetrainOptions r;
  r.out = o.out;
  r.preset = o.preset;
  r.train_preset = o.train_preset;
  r.table2_preset = o.table2_preset;
  r.table1_agents = table1Agents();
  r.threads = o.threads;
  r.batch = o.batch;
  r.limit = o.limit;
  r.max_steps = o.max_steps;
  r.train_homes = o.train_homes;
  r.ddppo_steps = o.ddppo_steps;
  r.train_epochs = o.train_epochs;
  const std::vector<Stage> stages = retrainStages(r);
  if (!o.plan) prepareRunDir(o, fs::path(o.out), true);
  PipelineOptions p;
  p.dir = o.out;
  p.program = selfExecutable();
  p.label = fmt::format("reproduce --retrain ({} episodes, {} training)", o.preset, retrainPreset(r));
  p.plan_only = o.plan;
  std::istringstream words(o.launcher);
  for (std::string w; words >> w;) p.launcher.push_back(w);
  p.provenance = nlohmann::json::parse(processProvenanceJson());
  runPipeline(stages, p);
}

void reproduce(const ReproduceOptions& o) {
  if (o.max_steps < 1) fail("--max-steps must be >= 1, got {}", o.max_steps);
  if (o.retrain) {
    retrain(o);
    return;
  }
  const auto t0 = Clock::now();
  if (o.out.empty()) fail("--out RUN_DIR is required");
  episodes::presetQuotas(o.preset);  // an unknown preset fails before anything is written
  const Progress::Style style = parseProgressStyle(o.progress);
  const fs::path out(o.out);
  const EvalRunOptions::Shard shard = o.mpi ? mpiShard() : EvalRunOptions::Shard{};
  const bool lead = shard.rank == 0;
  prepareRunDir(o, out, lead);

  auto cache = std::make_shared<SceneCache>(scenes::UpAxis::Y, sim::AgentShape{});
  const RunContext context{o, out, prepareData(o, out, style, cache), style, cache, shard};
  ReproduceResults results = runAll(context);
  if (!lead) return;
  if (o.table == 2) {
    printAblationTable(o, out, results, t0);
    return;
  }
  writeAndPrintTable(o, out, results, t0);
}

}  // namespace

void registerReproduceCommand(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  o->threads = hardwareThreads();
  CLI::App* cmd = app.add_subcommand("reproduce", "the main job: data, every baseline, the paper-layout table");
  cmd->add_option("--preset", o->preset, "quick (10 episodes per split), medium (100 per split) or paper (NRNS-sized)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "RUN_DIR; each agent goes to RUN_DIR/<agent>/")->required();
  cmd->add_flag("--resume", o->resume, "continue an interrupted reproduce");
  cmd->add_flag("--trajectories", o->trajectories, "trajectory pictures in RUN_DIR/<agent>/trajectories/");
  cmd->add_option("--threads", o->threads, "worker threads")->capture_default_str();
  cmd->add_option("--batch", o->batch, "episodes per worker in lockstep")->capture_default_str();
  cmd->add_option("--compute-threads", o->compute_threads, "compute threads per worker; 0 = cores / --threads")
      ->capture_default_str();
  cmd->add_option("--data", o->data, "where scenes and episodes are generated/reused (default RUN_DIR/data)");
  cmd->add_option("--scene-count", o->scene_count, "homes of the test set to use (-1 = all 14)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "episode generation seed")->capture_default_str();
  cmd->add_option("--width", o->width, "render width (NRNS: 640)")->capture_default_str();
  cmd->add_option("--height", o->height, "render height (NRNS: 480)")->capture_default_str();
  cmd->add_option("--progress", o->progress, "auto, live, log or quiet")->capture_default_str();
  cmd->add_option("--table", o->table, "1: every agent (Table 1); 2: FeudalNav's 11 ablation rows (Table 2)")
      ->capture_default_str();
  cmd->add_option("--models", o->models,
                  "a model directory (each agent whose kind its model.json declares runs with it) or a directory "
                  "laid out like models/ (agent models by their shipped names); others use the shipped models");
  cmd->add_option("--limit", o->limit, "at most this many episodes per split (0 = all)")->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "actions before an episode ends (NRNS: 500; fewer: a smoke test)")
      ->capture_default_str();
  cmd->add_flag("--mpi", o->mpi, "under mpirun: each run's episodes shared by the ranks; rank 0 writes the tables");
  cmd->add_option("--agents", o->agents, "Table 1's agents (default: every registered one), py:module:Class too")
      ->delimiter(',');
  cmd->add_option("--sim-config", o->sim_config, "YAML of sliding, actuation noise and pose noise for every run (configs/sim/)");
  cmd->add_flag("--retrain", o->retrain,
                "the whole paper from scratch: train homes, demonstrations, every learned agent, Tables 1 and 2, the "
                "report, as resumable stages (RUN_DIR/pipeline.json)");
  cmd->add_option("--train-preset", o->train_preset, "with --retrain: every trainer's preset, quick, cpu or paper "
                  "(default: quick for --preset quick, else cpu)");
  cmd->add_option("--table2-preset", o->table2_preset,
                  "with --retrain: Table 2's episodes, quick, medium or paper (default: medium for --preset paper, "
                  "else --preset)");
  cmd->add_option("--train-homes", o->train_homes, "with --retrain: train homes (0 = quick 5, else 50)")
      ->capture_default_str();
  cmd->add_option("--ddppo-steps", o->ddppo_steps, "with --retrain: DD-PPO's steps (0 = the train preset's)")
      ->capture_default_str();
  cmd->add_option("--train-epochs", o->train_epochs,
                  "with --retrain: BC's and NRNS's epochs (0 = the train preset's; a smoke test's knob)")
      ->capture_default_str();
  cmd->add_option("--launcher", o->launcher,
                  "with --retrain: the command that starts the evaluations and episode generation over MPI ranks, "
                  "e.g. \"mpirun -n 4\" (they get --mpi; training runs in one process)");
  cmd->add_flag("--plan", o->plan, "with --retrain: print the stages, what is done and the estimates; run nothing");
  cmd->callback([o] { runOnRanks(o->mpi, [&] {
    if (!o->sim_config.empty()) o->sim_settings = readSimSettings(o->sim_config);
    reproduce(*o);
  }); });
}

}  // namespace navbench::app
