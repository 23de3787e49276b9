#include "eval/Soak.h"

#include "core/Error.h"
#include "core/ProcessMemory.h"
#include "eval/SceneCache.h"

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

namespace navbench::eval {

namespace {

double residentMb() { return static_cast<double>(residentBytes()) / (1024.0 * 1024.0); }

}  // namespace

namespace {

/// The least-squares line through the samples from `from` on, per episode.
struct Fit {
  double slope = 0.0, stderr_slope = 0.0;
};

Fit fitSamples(const std::vector<RssSample>& samples, size_t from) {
  double n = 0, sx = 0, sy = 0;
  for (const RssSample& s : samples) {
    if (s.episodes < from) continue;
    n += 1;
    sx += static_cast<double>(s.episodes);
    sy += s.rss_mb;
  }
  if (n < 2) fail("a memory slope needs 2 samples from episode {} on, got {}", from, n);
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0;
  for (const RssSample& s : samples) {
    if (s.episodes < from) continue;
    const double dx = static_cast<double>(s.episodes) - mx;
    sxx += dx * dx;
    sxy += dx * (s.rss_mb - my);
  }
  if (sxx == 0) fail("a memory slope needs samples at more than one episode count");
  Fit f;
  f.slope = sxy / sxx;
  double ssr = 0;
  for (const RssSample& s : samples) {
    if (s.episodes < from) continue;
    const double r = s.rss_mb - (my + f.slope * (static_cast<double>(s.episodes) - mx));
    ssr += r * r;
  }
  f.stderr_slope = n > 2 ? std::sqrt(ssr / (n - 2) / sxx) : std::numeric_limits<double>::quiet_NaN();
  return f;
}

}  // namespace

double rssSlopePer1000(const std::vector<RssSample>& samples, size_t from) {
  return 1000.0 * fitSamples(samples, from).slope;
}

double rssSlopeStdErrPer1000(const std::vector<RssSample>& samples, size_t from) {
  return 1000.0 * fitSamples(samples, from).stderr_slope;
}

SoakResult runSoak(const agents::AgentSpec& agent, SoakRequest request) {
  if (request.eval.episodes.empty()) fail("soak: the episode set is empty");
  if (request.episodes < 2) fail("soak: --episodes must be >= 2, got {}", request.episodes);
  if (request.sample_every == 0) fail("soak: --sample-every must be >= 1");
  SoakResult result;
  result.warmup = request.warmup ? request.warmup : request.episodes / 10;
  if (result.warmup + request.sample_every >= request.episodes)
    fail("soak: {} episodes leave no room for 2 samples after a warm-up of {} (every {})", request.episodes,
         result.warmup, request.sample_every);

  // The set, cycled: one evaluation per pass over it (the evaluator orders a
  // run's episodes by scene, so one long run would visit each scene once),
  // each pass with fresh workers and simulators on the same scene cache.
  const std::vector<EvalEpisode> set = std::move(request.eval.episodes);
  std::mutex m;
  size_t done = 0;
  result.samples.push_back({0, residentMb()});
  Progress progress(agent.name() + " soak", request.episodes, 0, request.progress);
  EvalRequest pass = request.eval;
  pass.on_result = [&](const metrics::EpisodeResult& r) {
    std::lock_guard<std::mutex> lock(m);
    ++done;
    result.successes += r.success ? 1 : 0;
    if (done % request.sample_every == 0 || done == request.episodes) result.samples.push_back({done, residentMb()});
    progress.episodeDone(r.success, r.steps);
  };
  if (!pass.cache) pass.cache = std::make_shared<SceneCache>(pass.up, pass.sim.agent);
  for (size_t first = 0; first < request.episodes; first += set.size()) {
    const size_t n = std::min(set.size(), request.episodes - first);
    pass.episodes.assign(set.begin(), set.begin() + static_cast<std::ptrdiff_t>(n));
    const EvalStats s = runEvaluation(agent, pass);
    result.stats.episodes += s.episodes;
    result.stats.steps += s.steps;
    result.stats.wall_seconds += s.wall_seconds;
    result.stats.scene_load_seconds += s.scene_load_seconds;
    result.stats.agent_seconds += s.agent_seconds;
    result.stats.renderer = s.renderer;
    result.stats.workers = s.workers;
    result.stats.compute_threads_per_worker = s.compute_threads_per_worker;
    // Freed memory the allocator still holds is given back first when asked:
    // what stays resident is then what the process keeps.
    if (request.trim_between_passes) malloc_trim(0);
    result.between_passes.push_back({first + n, residentMb()});
  }
  progress.finish();

  const auto after_warmup = std::count_if(result.between_passes.begin(), result.between_passes.end(),
                                          [&](const RssSample& s) { return s.episodes >= result.warmup; });
  result.slope_from_passes = after_warmup >= 2;
  const std::vector<RssSample>& fitted = result.slope_from_passes ? result.between_passes : result.samples;
  result.slope_mb_per_1000 = rssSlopePer1000(fitted, result.warmup);
  result.slope_stderr_mb_per_1000 = rssSlopeStdErrPer1000(fitted, result.warmup);
  for (const RssSample& s : fitted)
    if (s.episodes >= result.warmup && result.rss_start_mb == 0.0) result.rss_start_mb = s.rss_mb;
  for (const auto* series : {&result.samples, &result.between_passes})
    for (const RssSample& s : *series) result.rss_peak_mb = std::max(result.rss_peak_mb, s.rss_mb);
  result.rss_end_mb = result.between_passes.back().rss_mb;
  return result;
}

}  // namespace navbench::eval
