#include "metrics/Spl.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace navbench::metrics {

namespace {
bool finite(const Point3& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}
}  // namespace

double euclideanDistance(const Point3& a, const Point3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

bool isSuccess(bool stop_called, double distance_to_goal) {
  return stop_called && distance_to_goal <= kSuccessRadius;  // NaN compares false
}

bool isValidShortestLength(double length_shortest) {
  return std::isfinite(length_shortest) && length_shortest > 0.0;
}

double splValue(bool success, double length_shortest, double path_length) {
  if (!isValidShortestLength(length_shortest)) {
    fail("length_shortest {} m cannot score an episode (must be finite and > 0)", length_shortest);
  }
  if (!std::isfinite(path_length) || path_length < 0.0) {
    fail("path_length {} m must be finite and >= 0", path_length);
  }
  if (!success) return 0.0;
  return length_shortest / std::max(length_shortest, path_length);
}

EpisodeScore scoreEpisode(const EpisodeEnd& end) {
  EpisodeScore score;
  if (!isValidShortestLength(end.length_shortest)) {
    score.termination = Termination::InvalidEpisode;
    score.message = fmt::format("length_shortest {} m is not finite and > 0", end.length_shortest);
    score.final_distance_to_goal = std::numeric_limits<double>::quiet_NaN();
    return score;
  }
  if (!finite(end.goal_position)) {
    score.termination = Termination::InvalidEpisode;
    score.message = fmt::format("goal position [{}, {}, {}] is not finite", end.goal_position[0],
                                end.goal_position[1], end.goal_position[2]);
    score.final_distance_to_goal = std::numeric_limits<double>::quiet_NaN();
    return score;
  }
  if (!finite(end.final_position)) {
    fail("final agent position [{}, {}, {}] is not finite", end.final_position[0],
         end.final_position[1], end.final_position[2]);
  }
  if (!std::isfinite(end.path_length) || end.path_length < 0.0) {
    fail("path_length {} m must be finite and >= 0", end.path_length);
  }
  score.final_distance_to_goal = euclideanDistance(end.final_position, end.goal_position);
  if (end.agent_error) {
    score.termination = Termination::AgentError;
    score.message = end.agent_error_message;
    return score;
  }
  score.success = isSuccess(end.stop_called, score.final_distance_to_goal);
  score.spl = splValue(score.success, end.length_shortest, end.path_length);
  if (score.success) {
    score.termination = Termination::Success;
  } else if (end.stop_called) {
    score.termination = Termination::StoppedFar;
    score.message = fmt::format("stopped {:.3f} m from the goal", score.final_distance_to_goal);
  } else {
    score.termination = Termination::Timeout;
  }
  return score;
}

void applyScore(EpisodeResult& record, const EpisodeEnd& end, const EpisodeScore& score) {
  record.success = score.success;
  record.spl = score.spl;
  record.termination = score.termination;
  record.message = score.message;
  record.final_distance_to_goal = score.final_distance_to_goal;
  record.stop_called = end.stop_called;
  record.length_shortest = end.length_shortest;
  record.path_length = end.path_length;
}

EpisodeResult invalidEpisodeResult(std::string agent, PathType path_type, Difficulty difficulty,
                                   std::string scene_id, std::string episode_id,
                                   double length_shortest, std::string why) {
  EpisodeResult r;
  r.agent = std::move(agent);
  r.path_type = path_type;
  r.difficulty = difficulty;
  r.scene_id = std::move(scene_id);
  r.episode_id = std::move(episode_id);
  r.length_shortest = length_shortest;
  r.termination = Termination::InvalidEpisode;
  r.message = std::move(why);
  return r;
}

}  // namespace navbench::metrics
