#pragma once
// EpisodeResult: the record of one finished episode, one line of
// RUN_DIR/episodes.jsonl. The evaluator fills the identity and measured
// fields, scores them with metrics::scoreEpisode (Spl.h) and appends the
// record with metrics::RunLog.
#include "core/Split.h"

#include <limits>
#include <string>
#include <string_view>

namespace navbench::metrics {

using navbench::Difficulty;
using navbench::PathType;

/// How an episode ended (see Spl.h for the precedence rules).
enum class Termination {
  Success,         ///< STOP called within kSuccessRadius of the goal.
  StoppedFar,      ///< STOP called farther than kSuccessRadius from the goal.
  Timeout,         ///< the action budget ran out without STOP.
  AgentError,      ///< the agent threw; counted as a failure.
  InvalidEpisode,  ///< the episode itself is unusable (e.g. length_shortest <= 0); excluded from means.
};

/// "success", "stopped_far", "timeout", "agent_error", "invalid_episode".
std::string_view terminationName(Termination termination);

/// Inverse of terminationName; throws navbench::Error naming the value.
Termination parseTermination(std::string_view name);

/// Identity of one episode run by one agent: the resume and de-duplication
/// key of a run log, "agent|path_type|difficulty|scene_id|episode_id".
std::string episodeKey(std::string_view agent, PathType path_type, Difficulty difficulty,
                       std::string_view scene_id, std::string_view episode_id);

/// Within the success radius, the agent faces the goal view when its heading
/// is within this many degrees of the goal pose's heading.
inline constexpr double kGoalViewDeg = 45.0;

/// One finished episode. Distances in meters, times in seconds.
/// Non-finite doubles are written to JSON as null (NaN: "not measured") or
/// the strings "inf"/"-inf", and read back the same way.
struct EpisodeResult {
  // Identity.
  std::string episode_id;  ///< as in the episode file (numbers written as decimal strings)
  std::string scene_id;    ///< as in the episode file
  PathType path_type = PathType::Straight;
  Difficulty difficulty = Difficulty::Easy;
  std::string agent;       ///< registered agent name; one table row per agent

  // Scores (filled by scoreEpisode).
  bool success = false;
  double spl = 0.0;  ///< in [0, 1]; 0 unless success
  Termination termination = Termination::Timeout;
  std::string message;  ///< human-readable detail (error text, why invalid); may be empty

  // Measurements.
  double length_shortest = 0.0;  ///< l: the episode's geodesic start-goal distance
  double path_length = 0.0;      ///< p: sum of per-step displacements actually walked
  /// 3-D Euclidean distance from the final agent position to the goal; NaN if unknown.
  double final_distance_to_goal = std::numeric_limits<double>::quiet_NaN();
  /// Geodesic distance from the final position to the goal; +inf when
  /// unreachable, NaN when not computed.
  double final_geodesic_to_goal = std::numeric_limits<double>::quiet_NaN();
  // Failure accounting (metrics/Failures.h). Records written before these
  // fields existed read as "not measured": NaN, -1 and false.
  /// The smallest distance to the goal as success measures it (3-D
  /// Euclidean) over every pose of the episode, the start included; NaN if unknown.
  double min_distance_to_goal = std::numeric_limits<double>::quiet_NaN();
  /// The first step (0 = the start) at which that distance was within the
  /// success radius; -1 (JSON null) if never.
  int first_step_within_success = -1;
  /// At some step the agent was within the success radius and facing within
  /// kGoalViewDeg of the goal's heading: the goal view was in front of it.
  bool goal_in_view_within_success = false;
  bool stop_called = false;
  int steps = 0;       ///< actions taken, STOP included
  int collisions = 0;  ///< steps whose forward motion collided
  double wall_seconds = 0.0;  ///< wall time of the episode (not part of any score)

  /// episodeKey() of this record.
  std::string key() const;
  /// True for every termination but InvalidEpisode: the record counts in means.
  bool countsInMetrics() const { return termination != Termination::InvalidEpisode; }
};

/// The record as one JSON object on one line (no newline; newlines inside
/// strings are escaped), fields in a fixed order: one line of a run log.
std::string toJsonLine(const EpisodeResult& result);

/// Parses and validates one JSON record: every field present with the right
/// type, known enum names, spl in [0, 1], spl == 0 unless success, success iff
/// termination == success, non-negative counts; the failure-accounting
/// fields are optional (older logs) but consistent with each other when
/// present. Unknown extra fields are
/// ignored (forward compatibility). Throws navbench::Error for text that is
/// not JSON, or naming the field.
EpisodeResult parseEpisodeResult(const std::string& line);

/// True if every field is equal (NaN equal to NaN); for tests and resume checks.
bool sameRecord(const EpisodeResult& a, const EpisodeResult& b);

}  // namespace navbench::metrics
