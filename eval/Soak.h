#pragma once
// A soak run: one agent through many episodes in one process, resident
// memory sampled as episodes finish, and the memory's trend. A leak of a few
// kilobytes an episode shows as a slope of megabytes per thousand episodes,
// which a single evaluation would never notice.
#include "agents/AgentRegistry.h"
#include "core/Progress.h"
#include "eval/Evaluator.h"

#include <cstddef>
#include <vector>

namespace navbench::eval {

struct RssSample {
  size_t episodes = 0;  ///< finished when sampled
  double rss_mb = 0.0;  ///< resident set, MiB
};

/// Least-squares slope of rss_mb over episodes, per 1,000 episodes, of the
/// samples with episodes >= `from` (the warm-up before it fills caches and
/// pools, and is left out). Throws navbench::Error for fewer than 2 such
/// samples or when they all sit at one episode count.
double rssSlopePer1000(const std::vector<RssSample>& samples, size_t from);
/// The same slope's standard error (ordinary least squares); NaN for 2 samples.
double rssSlopeStdErrPer1000(const std::vector<RssSample>& samples, size_t from);

struct SoakRequest {
  EvalRequest eval;          ///< its episodes are cycled until `episodes` have run
  size_t episodes = 2000;
  size_t sample_every = 50;  ///< episodes between RSS samples
  size_t warmup = 0;         ///< episodes before the slope's first sample (0: a tenth of `episodes`)
  Progress::Style progress = Progress::Style::Auto;
  /// malloc_trim(0) before each between-pass sample: glibc hands freed pages
  /// back, so the samples wander less with what the allocator keeps.
  bool trim_between_passes = false;
};

struct SoakResult {
  EvalStats stats;
  std::vector<RssSample> samples;  ///< the first at 0 episodes, before any ran
  /// After each pass over the set, when no episode is in flight: what stays
  /// resident from one pass to the next. The slope is fitted to these when
  /// 2 or more follow the warm-up (in-run samples swing with what the
  /// episodes in flight hold), else to `samples`.
  std::vector<RssSample> between_passes;
  bool slope_from_passes = false;
  size_t warmup = 0;
  double slope_mb_per_1000 = 0.0;
  double slope_stderr_mb_per_1000 = 0.0;  ///< its standard error (NaN with 2 samples)
  double rss_start_mb = 0.0;  ///< the fitted series' first sample at or after the warm-up
  double rss_end_mb = 0.0;    ///< after the last episode
  double rss_peak_mb = 0.0;
  size_t successes = 0;
};

/// Runs the soak. Throws navbench::Error for a request without episodes or
/// with sample_every 0, and for what runEvaluation throws.
SoakResult runSoak(const agents::AgentSpec& agent, SoakRequest request);

}  // namespace navbench::eval
