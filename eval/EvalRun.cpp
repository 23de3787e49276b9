#include "eval/EvalRun.h"

#include "eval/RunDirectory.h"
#include "episodes/Dataset.h"
#include "metrics/RunLog.h"
#include "metrics/Spl.h"
#include "metrics/Summary.h"
#include "metrics/Table.h"
#include "metrics/Table.h"
#include "core/Error.h"
#include "core/GracefulStop.h"
#include "core/Hash.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>

namespace fs = std::filesystem;

namespace navbench::eval {

namespace {

std::string absolute(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).string() : a.string();
}

/// FNV-1a over the episodes' identity and geometry: resume refuses a dataset
/// that changed under the same directory name.
std::string datasetFingerprint(const std::vector<EvalEpisode>& eps) {
  Fnv1a h;
  auto mix = [&](const std::string& s) { h.add(s); };
  for (const EvalEpisode& e : eps) {
    const auto& ep = e.episode;
    mix(ep.split().name());
    mix(ep.scene_id);
    mix(ep.episode_id);
    mix(fmt::format("{:.17g},{:.17g},{:.17g};{:.17g},{:.17g},{:.17g};{:.17g}", ep.start.position[0],
                    ep.start.position[1], ep.start.position[2], ep.goal.position[0], ep.goal.position[1],
                    ep.goal.position[2], ep.length_shortest));
  }
  return fmt::format("{:016x}", h.value());
}

/// A number as its shortest round-trip decimal (0.1f prints as 0.1, not
/// 0.100000001): yaml-cpp would print 17 digits.
std::string tidy(float v) { return fmt::format("{}", v); }

YAML::Node resolvedConfig(const EvalRunOptions& o, const agents::AgentSpec& spec,
                          const EvalRequest& req, const std::vector<EvalEpisode>& eps) {
  YAML::Node c(YAML::NodeType::Map);
  c["agent"] = spec.name();
  c["agent_options"] = YAML::Load(spec.optionsYaml());
  c["privileged"] = spec.privileged();
  if (spec.usesPose()) c["uses_pose"] = true;
  if (!spec.tableColumns().empty()) {
    YAML::Node columns(YAML::NodeType::Map);
    for (const auto& [column, label] : spec.tableColumns()) columns[column] = label;
    c["table_columns"] = columns;
  }
  c["episodes"] = absolute(o.episodes_dir);
  c["episodes_count"] = eps.size();
  c["episodes_fingerprint"] = datasetFingerprint(eps);
  c["scenes"] = absolute(o.scenes_dir);
  c["up"] = o.up;
  c["limit_per_split"] = o.limit;
  YAML::Node p(YAML::NodeType::Map);
  p["max_steps"] = req.max_steps;
  p["success_radius_m"] = fmt::format("{}", metrics::kSuccessRadius);
  p["forward_step_m"] = tidy(req.sim.forward_step);
  p["turn_deg"] = tidy(req.sim.turn_deg);
  p["agent_height_m"] = tidy(req.sim.agent.height);
  p["agent_radius_m"] = tidy(req.sim.agent.radius);
  p["camera_height_m"] = tidy(req.sim.camera_height);
  p["camera_width"] = req.sim.camera.width;
  p["camera_height_px"] = req.sim.camera.height;
  p["camera_hfov_deg"] = tidy(req.sim.camera.hfov_deg);
  c["protocol"] = p;
  if (!o.sim_settings.isDefault()) {
    c["sim_settings"] = simSettingsNode(o.sim_settings);
    c["sim_label"] = simSettingsLabel(o.sim_settings);
  }
  c["episode_seed"] = "splitmix64(fnv1a64(\"path_type/difficulty/scene_id/episode_id\"))";
  c["threads"] = req.threads;  // volatile: does not change results
  c["batch"] = req.batch;      // volatile: does not change results
  return c;
}

/// YAML text of a node, block style, as written to config.yaml.
std::string yamlText(const YAML::Node& node) {
  YAML::Emitter out;
  // 15 digits: 0.1 prints as 0.1 and still round-trips every option we write.
  out.SetDoublePrecision(15);
  out << node;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

std::vector<EvalEpisode> loadEvalEpisodes(const std::string& episodes_dir, const std::string& scenes_dir,
                                          int limit) {
  if (!fs::is_directory(episodes_dir)) fail("episodes directory '{}' does not exist", episodes_dir);
  if (!fs::is_directory(scenes_dir)) fail("scenes directory '{}' does not exist", scenes_dir);
  const std::vector<episodes::Episode> all = episodes::readDataset(episodes_dir);
  std::vector<EvalEpisode> out;
  std::map<int, int> perSplit;
  std::map<std::string, std::string> resolved;  // scene_id -> path
  for (const episodes::Episode& ep : all) {
    if (limit > 0 && perSplit[ep.split().index()]++ >= limit) continue;
    auto it = resolved.find(ep.scene_id);
    if (it == resolved.end()) {
      const std::string file = episodes::splitPath(episodes_dir, ep.split());
      it = resolved.emplace(ep.scene_id, episodes::resolveScenePath(ep, scenes_dir, file)).first;
    }
    out.push_back({ep, it->second});
  }
  if (out.empty()) fail("episodes directory '{}' holds no episodes", episodes_dir);
  return out;
}

Progress::Style parseProgressStyle(const std::string& s) {
  if (s == "auto") return Progress::Style::Auto;
  if (s == "live") return Progress::Style::Live;
  if (s == "log") return Progress::Style::Log;
  if (s == "quiet") return Progress::Style::Quiet;
  fail("--progress must be auto, live, log or quiet, got '{}'", s);
}


size_t mergeRankLogs(const fs::path& run_dir, bool fsync_each) {
  const fs::path ranks = run_dir / "ranks";
  if (!fs::is_directory(ranks)) return 0;
  std::vector<std::pair<int, fs::path>> files;
  for (const auto& e : fs::directory_iterator(ranks)) {
    const std::string name = e.path().filename().string();
    int r = -1;
    // The whole name must match: sscanf stops at the first literal that differs (rank-0.stats.json).
    if (std::sscanf(name.c_str(), "rank-%d", &r) == 1 && r >= 0 && name == fmt::format("rank-{}.jsonl", r))
      files.push_back({r, e.path()});
  }
  std::sort(files.begin(), files.end());
  metrics::RunLog::Options options;
  options.fsync_each = fsync_each;
  metrics::RunLog log(run_dir, metrics::RunLog::Mode::Resume, options);
  size_t moved = 0;
  for (const auto& [r, file] : files)
    for (const metrics::EpisodeResult& rec : metrics::readRunLog(file, true).records) moved += log.append(rec) ? 1 : 0;
  for (const auto& [r, file] : files) fs::remove(file);  // every record is in episodes.jsonl now
  std::error_code ec;
  fs::remove(ranks, ec);  // when empty
  return moved;
}

namespace {

/// Every rank's figures summed; the wall time is the slowest rank's.
EvalStats sumRankStats(const std::vector<EvalStats>& ranks) {
  EvalStats sum = ranks.front();  // renderer and per-worker threads: rank 0's
  for (size_t r = 1; r < ranks.size(); ++r) {
    sum.episodes += ranks[r].episodes;
    sum.steps += ranks[r].steps;
    sum.wall_seconds = std::max(sum.wall_seconds, ranks[r].wall_seconds);
    sum.scene_load_seconds += ranks[r].scene_load_seconds;
    sum.agent_seconds += ranks[r].agent_seconds;
    sum.workers += ranks[r].workers;
  }
  return sum;
}

}  // namespace

EvalRunOutcome runEvalToDirectory(const EvalRunOptions& o) {
  if (o.threads < 1) fail("--threads must be >= 1, got {}", o.threads);
  if (o.batch < 1) fail("--batch must be >= 1, got {}", o.batch);
  if (o.limit < 0) fail("--limit must be >= 0, got {}", o.limit);
  if (o.max_steps < 1) fail("--max-steps must be >= 1, got {}", o.max_steps);
  if (o.width < 1 || o.height < 1) fail("render size must be positive, got {}x{}", o.width, o.height);
  if (o.out.empty()) fail("--out RUN_DIR is required");

  // Everything that can be wrong with the input is found before RUN_DIR is touched.
  const agents::AgentRegistry& registry = o.registry ? *o.registry : agents::AgentRegistry::builtin();
  const agents::AgentSpec spec = registry.resolveFile(o.agent, o.agent_config);
  EvalRequest req;
  req.episodes = loadEvalEpisodes(o.episodes_dir, o.scenes_dir, o.limit);
  req.threads = o.threads;
  req.batch = o.batch;
  req.max_steps = o.max_steps;
  req.compute_threads = o.compute_threads;
  req.cache = o.cache;
  req.up = scenes::parseUpAxis(o.up);
  req.sim.camera.width = o.width;
  req.sim.camera.height = o.height;
  req.sim.sliding = o.sim_settings.sliding;
  req.sim.actuation = o.sim_settings.actuation;
  req.pose_noise = o.sim_settings.pose;
  const YAML::Node config = resolvedConfig(o, spec, req, req.episodes);

  const EvalRunOptions::Shard& shard = o.shard;
  const bool sharded = static_cast<bool>(shard.barrier);
  if (shard.ranks < 1 || shard.rank < 0 || shard.rank >= shard.ranks)
    fail("rank {} of {} ranks is out of range", shard.rank, shard.ranks);
  const bool lead = shard.rank == 0;
  // Rank 0 creates (or checks) the directory and folds in the rank logs an
  // interrupted run left; the others then join the directory it made.
  std::optional<RunDirectory> made;
  if (lead) {
    made.emplace(o.out, yamlText(config), o.resume);
    if (const size_t moved = mergeRankLogs(made->path(), o.fsync_each); moved > 0)
      std::fprintf(stderr, "navbench: %s: %zu records of an earlier run's ranks merged into %s\n", o.out.c_str(), moved,
                   metrics::kRunLogFileName);
  }
  if (sharded) shard.barrier();
  if (!lead) made.emplace(o.out, yamlText(config), /*resume=*/true);
  const RunDirectory& dir = *made;
  metrics::RunLog::Options logOptions;
  logOptions.fsync_each = o.fsync_each;
  if (sharded) logOptions.file_name = fmt::format("rank-{}.jsonl", shard.rank);
  metrics::RunLog log(sharded ? dir.path() / "ranks" : dir.path(),
                      o.resume || sharded ? metrics::RunLog::Mode::Resume : metrics::RunLog::Mode::Create, logOptions);
  // What is finished is what episodes.jsonl holds (the rank logs were merged into it).
  const metrics::RunLogContents main_log =
      sharded ? metrics::readRunLog(dir.path() / metrics::kRunLogFileName, true) : metrics::RunLogContents{};
  const metrics::RunLogContents& existing = sharded ? main_log : log.existing();
  if (existing.truncated_tail) {
    std::fprintf(stderr, "navbench: %s: %s; redoing that episode\n", (dir.path() / metrics::kRunLogFileName).c_str(),
                 existing.truncated_tail->c_str());
  }

  EvalRunOutcome outcome;
  std::vector<EvalEpisode> todo;
  for (EvalEpisode& e : req.episodes) {
    const auto& ep = e.episode;
    const std::string key = metrics::episodeKey(spec.name(), ep.path_type, ep.difficulty, ep.scene_id,
                                                ep.episode_id);
    if (existing.finished(key)) {
      ++outcome.skipped;
    } else {
      todo.push_back(std::move(e));
    }
  }
  const size_t total = todo.size() + outcome.skipped;
  if (sharded) {  // this rank's deal of what is left
    std::vector<EvalEpisode> mine;
    for (size_t i = static_cast<size_t>(shard.rank); i < todo.size(); i += static_cast<size_t>(shard.ranks))
      mine.push_back(std::move(todo[i]));
    todo = std::move(mine);
  }
  req.episodes = std::move(todo);
  if (o.trajectories) req.trajectories_dir = (dir.path() / "trajectories").string();

  const std::string label = sharded ? fmt::format("{} [rank {}/{}]", spec.name(), shard.rank, shard.ranks) : spec.name();
  Progress progress(label, sharded ? req.episodes.size() : total, sharded ? 0 : outcome.skipped, o.progress);
  req.on_result = [&](const metrics::EpisodeResult& r) {
    log.append(r);
    progress.episodeDone(r.success, r.steps);
  };

  SessionProvenance session;
  session.agent = spec.name();
  session.threads = o.threads;
  session.batch = o.batch;
  session.episodes_total = total;
  session.episodes_already_done = outcome.skipped;
  session.episode_seed = config["episode_seed"].as<std::string>();
  if (const YAML::Node seed = YAML::Load(spec.optionsYaml())["seed"]) session.agent_seed = seed.as<int64_t>();
  // Every model file the agent's options name, with its size and hash, so a
  // row can always say which weights made it.
  for (const std::string& file : spec.modelFiles()) {
    std::ifstream in(file, std::ios::binary);
    if (!in) fail("model file '{}' cannot be read", file);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    session.model_files.push_back({file, bytes.size(), fmt::format("{:016x}", fnv1a(bytes))});
  }
  // Datasets made by reproduce/bench carry a stamp naming preset and seed.
  if (std::ifstream stamp(fs::path(o.episodes_dir) / "COMPLETE"); stamp) {
    std::string line;
    std::getline(stamp, line);
    session.dataset_generation = line;
  }
  if (!o.sim_settings.isDefault()) session.sim_settings_json = simSettingsJson(o.sim_settings);
  session.ranks = shard.ranks;
  dir.checkModelFilesUnchanged(session.model_files);  // every rank: they fail together, before any barrier
  // A resume of a finished row runs nothing: it leaves the provenance as the
  // sittings that made the records wrote it, instead of adding an empty one.
  const bool already_finished = dir.resumed() && total > 0 && outcome.skipped == total;
  if (lead && !already_finished) dir.writeProvenance(session);

  // INT or TERM lets the running episodes finish and this row's provenance
  // and tables be written (below) before the run stops. Not across MPI
  // ranks: there a signal ends the processes, as it always did.
  std::optional<GracefulStop> graceful;
  if (!sharded) graceful.emplace();
  outcome.stats = runEvaluation(spec, req);
  progress.finish();
  std::vector<EvalStats> per_rank;
  if (sharded) {
    dir.putRankStats(shard.rank, outcome.stats);
    // Read before the barrier: past it, rank 0 merges this log and removes it.
    if (!lead) outcome.records = metrics::readRunLog(log.file(), true).records;
    shard.barrier();  // every rank's records are in its log, and its figures beside it
    if (!lead) return outcome;
    for (int r = 0; r < shard.ranks; ++r) per_rank.push_back(dir.takeRankStats(r));
    outcome.stats = sumRankStats(per_rank);
    mergeRankLogs(dir.path(), o.fsync_each);
  }
  if (!already_finished) dir.updateProvenance(outcome.stats, per_rank);

  outcome.records = metrics::readRunDir(dir.path()).records;
  outcome.table = metrics::aggregate(outcome.records);
  const RunConfig labels = readRunConfig(dir.path());  // what the table command reads too
  for (auto& row : outcome.table) row.agent = rowLabel(row.agent, labels);
  metrics::writeSummary(dir.path(), outcome.records);
  writeTables(dir.path(), outcome.table);
  throwIfStopRequested();
  return outcome;
}

}  // namespace navbench::eval
