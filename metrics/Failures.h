#pragma once
// Failure accounting: where an episode failed, from its record alone.
// Every episode falls in exactly one class, tested in this order:
//   error             the agent threw, or the episode was invalid;
//   success           STOP within the success radius;
//   recognition_miss  within the radius and facing the goal view at some
//                     step (goal_in_view_within_success), but no stop there;
//   near_not_facing   within the radius at some step, never facing the goal;
//   stopped_away      STOP beyond the radius, never within it before;
//   exploration_miss  never within the radius, no STOP (the budget ran out).
// The classes of a split sum to 100%: recognition is the stop tier's share,
// exploration the map's and the waypoints'.
#include "metrics/EpisodeResult.h"

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace navbench::metrics {

enum class FailureClass { Success, StoppedAway, RecognitionMiss, NearNotFacing, ExplorationMiss, Error };
inline constexpr FailureClass kFailureClasses[] = {FailureClass::Success,         FailureClass::StoppedAway,
                                                   FailureClass::RecognitionMiss, FailureClass::NearNotFacing,
                                                   FailureClass::ExplorationMiss, FailureClass::Error};
inline constexpr size_t kFailureClassCount = 6;

/// "success", "stopped_away", "recognition_miss", "near_not_facing",
/// "exploration_miss", "error".
std::string_view failureClassName(FailureClass c);

/// The record's class. Throws navbench::Error naming the episode when a
/// record the class depends on was written without min_distance_to_goal
/// (logs older than failure accounting: rerun them).
FailureClass classifyEpisode(const EpisodeResult& r);

/// Episodes per class of one group.
struct FailureCounts {
  std::array<int, kFailureClassCount> count{};
  int total = 0;
  void add(FailureClass c);
  /// count / total in [0, 1]; 0 when empty.
  double fraction(FailureClass c) const;
};

/// One agent's breakdown: per split (path type x difficulty, index
/// pathType * 3 + difficulty), and the unweighted mean of the non-empty
/// splits' fractions per path type and over all six (as the tables average).
struct FailureBreakdown {
  std::string agent;
  std::array<FailureCounts, 6> splits;
  /// Fractions of class c: mean over the non-empty splits of `path` (or of
  /// all when `all` is true). 0 when every such split is empty.
  double meanFraction(FailureClass c, PathType path, bool all = false) const;
};

/// Breakdowns of the records, one per agent, in order of first appearance.
/// Records that do not count in means (invalid) are still classed (error).
std::vector<FailureBreakdown> failureBreakdowns(const std::vector<EpisodeResult>& records);

/// A plain-text table per breakdown: a row per split, the path types' means
/// and the mean of all, percentages per class.
std::string failureTableText(const std::vector<FailureBreakdown>& breakdowns);

/// The same as JSON: {"agents": [{"agent", "splits": {"straight/easy":
/// {"episodes", "success", ...}}, "straight", "curved", "average"}]};
/// fractions in [0, 1].
std::string failureTableJson(const std::vector<FailureBreakdown>& breakdowns);

}  // namespace navbench::metrics
