// `navbench bench eval --agent NAME --preset quick --threads K [--json]`:
// evaluator speed on the preset, scenes preloaded, nothing written.
//
// `navbench bench soak --agent NAME --episodes N [--json]`: the preset's
// episodes cycled through one process N times over, resident memory sampled
// as they finish, and its slope per 1,000 episodes (eval/Soak.h).
#include "apps/AgentCatalog.h"
#include "apps/Commands.h"
#include "core/Error.h"
#include "eval/BenchmarkData.h"
#include "eval/EvalRun.h"
#include "eval/Soak.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>

namespace navbench::app {

using namespace navbench::eval;

namespace {

/// What both benchmarks take: an agent, a preset's data, the evaluator's shape.
struct BenchOptions {
  std::string agent = "oracle";
  std::string agent_options;  ///< YAML file ("" = defaults)
  std::string preset = "quick";
  std::string data = "data";
  int threads = 1;
  int batch = 1;
  int compute_threads = 0;
  int scene_count = -1;
  uint64_t seed = 0;
  int width = 640;
  int height = 480;
  int limit = 0;
  int max_steps = kMaxEpisodeSteps;
  bool json = false;
  bool render = false;  ///< render RGB-D every step even for blind agents
};

void addBenchOptions(CLI::App* cmd, BenchOptions& o) {
  cmd->add_option("--agent", o.agent, "registered agent")->capture_default_str();
  cmd->add_option("--agent-config", o.agent_options, "YAML file of agent options (e.g. configs/feudalnav/*.yaml)");
  cmd->add_option("--preset", o.preset, "quick, medium or paper")->capture_default_str();
  cmd->add_option("--threads", o.threads, "worker threads")->capture_default_str();
  cmd->add_option("--batch", o.batch, "episodes per worker in lockstep")->capture_default_str();
  cmd->add_option("--compute-threads", o.compute_threads, "compute threads per worker; 0 = cores / --threads")
      ->capture_default_str();
  cmd->add_option("--data", o.data, "where preset data is generated/reused")->capture_default_str();
  cmd->add_option("--scene-count", o.scene_count, "homes of the test set (-1 = all 14)")->capture_default_str();
  cmd->add_option("--seed", o.seed, "episode generation seed")->capture_default_str();
  cmd->add_option("--width", o.width, "render width")->capture_default_str();
  cmd->add_option("--height", o.height, "render height")->capture_default_str();
  cmd->add_option("--limit", o.limit, "at most N episodes per split (0 = all)")->capture_default_str();
  cmd->add_option("--max-steps", o.max_steps, "actions before an episode ends (NRNS: 500)")->capture_default_str();
  cmd->add_flag("--json", o.json, "print one JSON object");
  cmd->add_flag("--render", o.render,
                "render RGB-D every step even when the agent reads no sensor (visual-agent cost)");
}

/// The agent and the evaluator's request on the preset's data (generated when missing).
struct BenchSetup {
  agents::AgentSpec spec;
  EvalRequest req;
};

BenchSetup prepareBench(const BenchOptions& o) {
  if (o.max_steps < 1) fail("--max-steps must be >= 1, got {}", o.max_steps);
  BenchSetup b{agentCatalog().resolveFile(o.agent, o.agent_options), {}};
  auto cache = std::make_shared<SceneCache>(scenes::UpAxis::Y, sim::AgentShape{});
  BenchmarkDataRequest dreq;
  dreq.data_dir = o.data;
  dreq.preset = o.preset;
  dreq.scene_count = o.scene_count;
  dreq.seed = o.seed;
  dreq.threads = o.threads;
  dreq.quiet = o.json;
  const BenchmarkData data = prepareBenchmarkData(dreq, cache);
  EvalRequest& req = b.req;
  req.episodes = loadEvalEpisodes(data.episodes_dir, data.scenes_dir, o.limit);
  req.threads = o.threads;
  req.batch = o.batch;
  req.compute_threads = o.compute_threads;
  req.max_steps = o.max_steps;
  req.sim.camera.width = o.width;
  req.sim.camera.height = o.height;
  req.cache = cache;
  req.preload_scenes = true;
  req.render_all_sensors = o.render;
  return b;
}

/// The figures both benchmarks print.
nlohmann::ordered_json benchJson(const BenchOptions& o, const BenchSetup& b, const EvalStats& s, size_t successes) {
  nlohmann::ordered_json j;
  j["agent"] = b.spec.name();
  j["preset"] = o.preset;
  j["threads"] = o.threads;
  j["batch"] = o.batch;
  j["workers"] = s.workers;
  j["compute_threads_per_worker"] = s.compute_threads_per_worker;
  j["width"] = o.width;
  j["height"] = o.height;
  j["max_steps"] = o.max_steps;
  j["episodes"] = s.episodes;
  j["steps"] = s.steps;
  j["wall_seconds"] = s.wall_seconds;
  j["episodes_per_second"] = s.wall_seconds > 0 ? s.episodes / s.wall_seconds : 0.0;
  j["steps_per_second"] = s.wall_seconds > 0 ? s.steps / s.wall_seconds : 0.0;
  j["success_rate"] = s.episodes ? static_cast<double>(successes) / s.episodes : 0.0;
  j["agent_seconds"] = s.agent_seconds;
  j["agent_ms_per_step"] = s.steps ? 1000.0 * s.agent_seconds / static_cast<double>(s.steps) : 0.0;
  j["scene_load_seconds"] = s.scene_load_seconds;
  j["rendering"] = o.render || b.spec.sensors().any();
  j["renderer"] = s.renderer;
  return j;
}

void benchEval(const BenchOptions& o) {
  BenchSetup b = prepareBench(o);
  std::mutex m;
  size_t successes = 0;
  b.req.on_result = [&](const metrics::EpisodeResult& r) {
    std::lock_guard<std::mutex> lock(m);
    successes += r.success ? 1 : 0;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const EvalStats s = runEvaluation(b.spec, b.req);
  nlohmann::ordered_json j = benchJson(o, b, s, successes);
  j["total_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("bench eval %s: %zu episodes, %lld steps in %.2f s: %.2f episodes/s, %.0f steps/s, %.2f ms a step "
                "in the agent (%d threads, %dx%d, %s)\n",
                b.spec.name().c_str(), s.episodes, s.steps, s.wall_seconds, j["episodes_per_second"].get<double>(),
                j["steps_per_second"].get<double>(), j["agent_ms_per_step"].get<double>(), o.threads, o.width,
                o.height, s.renderer.c_str());
  }
  std::fflush(stdout);
}

struct SoakOptions : BenchOptions {
  size_t episodes = 2000;
  size_t sample_every = 50;
  size_t warmup = 0;
  std::string progress = "auto";
  bool trim = false;
};

void benchSoak(const SoakOptions& o) {
  BenchSetup b = prepareBench(o);
  const size_t unique = std::min(o.episodes, b.req.episodes.size());
  SoakRequest req;
  req.eval = std::move(b.req);
  req.episodes = o.episodes;
  req.sample_every = o.sample_every;
  req.warmup = o.warmup;
  req.trim_between_passes = o.trim;
  req.progress = o.json && o.progress == "auto" ? Progress::Style::Quiet : parseProgressStyle(o.progress);
  const SoakResult r = runSoak(b.spec, std::move(req));
  nlohmann::ordered_json j = benchJson(o, b, r.stats, r.successes);
  j["unique_episodes"] = unique;
  j["warmup_episodes"] = r.warmup;
  j["rss_start_mb"] = r.rss_start_mb;
  j["rss_end_mb"] = r.rss_end_mb;
  j["rss_peak_mb"] = r.rss_peak_mb;
  j["rss_slope_mb_per_1000_episodes"] = r.slope_mb_per_1000;
  j["rss_slope_stderr_mb_per_1000_episodes"] = r.slope_stderr_mb_per_1000;
  j["malloc_trim_between_passes"] = o.trim;
  nlohmann::ordered_json samples = nlohmann::ordered_json::array();
  for (const RssSample& s : r.samples) samples.push_back({s.episodes, s.rss_mb});
  j["rss_samples"] = samples;  // [episodes, MiB]
  nlohmann::ordered_json passes = nlohmann::ordered_json::array();
  for (const RssSample& s : r.between_passes) passes.push_back({s.episodes, s.rss_mb});
  j["rss_between_passes"] = passes;  // [episodes, MiB] after each pass over the set
  j["slope_fitted_to"] = r.slope_from_passes ? "rss_between_passes" : "rss_samples";
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("bench soak %s: %zu episodes (%zu unique), %lld steps in %.0f s; RSS %.1f MiB after %zu warm-up "
                "episodes, %.1f MiB at the end, peak %.1f MiB; slope %.3f +- %.3f MiB per 1,000 episodes\n",
                b.spec.name().c_str(), r.stats.episodes, unique, r.stats.steps,
                r.stats.wall_seconds, r.rss_start_mb, r.warmup, r.rss_end_mb, r.rss_peak_mb, r.slope_mb_per_1000,
                r.slope_stderr_mb_per_1000);
  }
  std::fflush(stdout);
}

}  // namespace

void registerBenchEvalCommand(CLI::App& bench) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = bench.add_subcommand("eval", "evaluator speed: episodes/s and steps/s on a preset");
  addBenchOptions(cmd, *o);
  cmd->callback([o] { benchEval(*o); });
}

void registerBenchSoakCommand(CLI::App& bench) {
  auto o = std::make_shared<SoakOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "soak", "memory over many episodes in one process: RSS at the start and the end, its slope per 1,000 episodes");
  addBenchOptions(cmd, *o);
  cmd->add_option("--episodes", o->episodes, "episodes to run, the preset's set cycled")->capture_default_str();
  cmd->add_option("--sample-every", o->sample_every, "episodes between RSS samples")->capture_default_str();
  cmd->add_option("--warmup", o->warmup, "episodes left out of the slope (0 = a tenth of --episodes)")
      ->capture_default_str();
  cmd->add_option("--progress", o->progress, "auto, live, log or quiet (auto is quiet with --json)")
      ->capture_default_str();
  cmd->add_flag("--trim", o->trim, "malloc_trim(0) before each between-pass sample (what the allocator keeps, given back)");
  cmd->callback([o] { benchSoak(*o); });
}

}  // namespace navbench::app
