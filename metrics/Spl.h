#pragma once
// Success and SPL under the NRNS image-goal protocol.
//
//  success  iff the agent called STOP and the 3-D Euclidean distance from its
//           final position to the goal position is <= kSuccessRadius (1.0 m).
//           A stop at exactly 1.0 m counts: NRNS's evaluate_episode uses
//           `dist_to_goal <= 1.0` (Habitat's Success measure uses `<`; we follow
//           NRNS, whose protocol the paper evaluates). No tolerance is added.
//  SPL      S * l / max(l, p), l = length_shortest (the episode's geodesic
//           start-goal distance), p = path length actually walked. p < l
//           happens when the agent stops inside the radius: SPL is then 1.
//  invalid  l <= 0 or non-finite (or a non-finite goal): the episode cannot be
//           scored; it is recorded as InvalidEpisode and left out of means.
#include "metrics/EpisodeResult.h"
#include "core/Protocol.h"

#include <array>
#include <string>

namespace navbench::metrics {

/// Success radius in meters (NRNS: 1.0 m, inclusive).
inline constexpr double kSuccessRadius = kProtocol.success_radius_m;

/// A point in meters (Habitat frame: Y up).
using Point3 = std::array<double, 3>;

/// 3-D Euclidean distance in meters.
double euclideanDistance(const Point3& a, const Point3& b);

/// NRNS success: stop_called && distance_to_goal <= kSuccessRadius.
/// A NaN distance is never a success.
bool isSuccess(bool stop_called, double distance_to_goal);

/// True if l (meters) can score an episode: finite and > 0.
bool isValidShortestLength(double length_shortest);

/// SPL of one episode: success ? l / max(l, p) : 0, in [0, 1].
/// Throws navbench::Error if l is not finite and > 0, or p is negative or not finite.
double splValue(bool success, double length_shortest, double path_length);

/// What the evaluator knows when an episode ends.
struct EpisodeEnd {
  Point3 final_position{};  ///< agent position (meters) when the episode ended
  Point3 goal_position{};   ///< the episode's goal position (meters)
  bool stop_called = false;  ///< the agent's last action was STOP
  double length_shortest = 0.0;  ///< l from the episode file (meters)
  double path_length = 0.0;      ///< p: sum of per-step displacements (meters)
  bool agent_error = false;       ///< the agent threw during the episode
  std::string agent_error_message;  ///< what() of the agent's exception
};

/// The scores of one episode.
struct EpisodeScore {
  bool success = false;
  double spl = 0.0;
  double final_distance_to_goal = 0.0;  ///< meters; NaN for an invalid episode without positions
  Termination termination = Termination::Timeout;
  std::string message;
};

/// Scores an episode. Precedence: invalid l or goal -> InvalidEpisode;
/// agent_error -> AgentError; STOP within the radius -> Success; STOP outside
/// -> StoppedFar; otherwise Timeout. Throws navbench::Error if the final
/// position or path_length is not finite (a simulator fault, not an outcome).
EpisodeScore scoreEpisode(const EpisodeEnd& end);

/// Copies a score into a record (success, spl, termination, message,
/// final_distance_to_goal) and the measured inputs (stop_called,
/// length_shortest, path_length) so the record is self-consistent.
void applyScore(EpisodeResult& record, const EpisodeEnd& end, const EpisodeScore& score);

/// Record for an episode that could not be run at all (e.g. its scene is
/// missing or its start is not navigable): InvalidEpisode with `why`.
EpisodeResult invalidEpisodeResult(std::string agent, PathType path_type, Difficulty difficulty,
                                   std::string scene_id, std::string episode_id,
                                   double length_shortest, std::string why);

}  // namespace navbench::metrics
