#include "metrics/EpisodeResult.h"

#include "core/EnumNames.h"
#include "core/Error.h"
#include "core/Json.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace navbench::metrics {

namespace {

constexpr std::string_view kTerminationNames[] = {"success", "stopped_far", "timeout",
                                                  "agent_error", "invalid_episode"};

// JSON cannot hold NaN/inf: NaN -> null, +-inf -> "inf"/"-inf".
nlohmann::ordered_json number(double value) {
  if (std::isnan(value)) return nullptr;
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value;
}

// Records are read through core/Json.h with no source name: RunLog prefixes
// "FILE:LINE: bad record: " to every message.

std::string stringField(const JsonField& json, const char* name) {
  const JsonField value = json.at(name);  // "missing field 'NAME'"
  if (value.isString()) return value.asString();
  // NRNS episode ids are integers; accept them and keep the decimal text.
  if (value.isInteger()) return value.raw().dump();
  value.fail("must be a string, got " + value.raw().dump());
}

double doubleField(const JsonField& json, const char* name) {
  const JsonField value = json.at(name);
  if (value.isNumber()) return value.asDouble();
  if (value.isNull()) return std::numeric_limits<double>::quiet_NaN();
  if (value.isString() && value.asString() == "inf") return std::numeric_limits<double>::infinity();
  if (value.isString() && value.asString() == "-inf") return -std::numeric_limits<double>::infinity();
  value.fail("must be a number, null, \"inf\" or \"-inf\", got " + value.raw().dump());
}

double finiteField(const JsonField& json, const char* name) {
  const double value = doubleField(json, name);
  if (!std::isfinite(value)) fail("field '{}' must be a finite number, got {}", name, value);
  return value;
}

bool boolField(const JsonField& json, const char* name) {
  return json.at(name).asBool();  // "field 'NAME' is a string, expected a boolean"
}

/// A non-negative int: "field 'NAME' = -3: not an integer in [0, 2147483647]".
int countField(const JsonField& json, const char* name) {
  return json.at(name).asInt(0, std::numeric_limits<int>::max());
}

bool sameDouble(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

std::string_view terminationName(Termination t) { return kTerminationNames[static_cast<int>(t)]; }

Termination parseTermination(std::string_view name) {
  return parseName<Termination>(name, kTerminationNames, "termination");
}

std::string episodeKey(std::string_view agent, PathType path_type, Difficulty difficulty,
                       std::string_view scene_id, std::string_view episode_id) {
  return fmt::format("{}|{}|{}|{}|{}", agent, pathTypeName(path_type), difficultyName(difficulty),
                     scene_id, episode_id);
}

std::string EpisodeResult::key() const {
  return episodeKey(agent, path_type, difficulty, scene_id, episode_id);
}

std::string toJsonLine(const EpisodeResult& r) {
  nlohmann::ordered_json j;
  j["episode_id"] = r.episode_id;
  j["scene_id"] = r.scene_id;
  j["path_type"] = pathTypeName(r.path_type);
  j["difficulty"] = difficultyName(r.difficulty);
  j["agent"] = r.agent;
  j["success"] = r.success;
  j["spl"] = number(r.spl);
  j["termination"] = terminationName(r.termination);
  j["message"] = r.message;
  j["length_shortest"] = number(r.length_shortest);
  j["path_length"] = number(r.path_length);
  j["final_distance_to_goal"] = number(r.final_distance_to_goal);
  j["final_geodesic_to_goal"] = number(r.final_geodesic_to_goal);
  j["min_distance_to_goal"] = number(r.min_distance_to_goal);
  if (r.first_step_within_success >= 0) j["first_step_within_success"] = r.first_step_within_success;
  else j["first_step_within_success"] = nullptr;
  j["goal_in_view_within_success"] = r.goal_in_view_within_success;
  j["stop_called"] = r.stop_called;
  j["steps"] = r.steps;
  j["collisions"] = r.collisions;
  j["wall_seconds"] = number(r.wall_seconds);
  return j.dump();
}

EpisodeResult parseEpisodeResult(const std::string& line) {
  const JsonDoc doc = parseJson(line, "");  // "malformed JSON at byte B: ..."
  const JsonField j = doc.root();
  if (!j.isObject()) fail("a record must be a JSON object, got {}", j.raw().type_name());
  EpisodeResult r;
  r.episode_id = stringField(j, "episode_id");
  r.scene_id = stringField(j, "scene_id");
  r.agent = stringField(j, "agent");
  if (r.agent.empty()) fail("field 'agent' must not be empty");
  r.path_type = parsePathType(stringField(j, "path_type"));
  r.difficulty = parseDifficulty(stringField(j, "difficulty"));
  r.termination = parseTermination(stringField(j, "termination"));
  r.success = boolField(j, "success");
  r.spl = finiteField(j, "spl");
  r.message = j.has("message") ? stringField(j, "message") : std::string();
  // length_shortest may be bad exactly when the episode is invalid.
  r.length_shortest = doubleField(j, "length_shortest");
  r.path_length = doubleField(j, "path_length");
  r.final_distance_to_goal = doubleField(j, "final_distance_to_goal");
  r.final_geodesic_to_goal = doubleField(j, "final_geodesic_to_goal");
  if (j.has("min_distance_to_goal")) r.min_distance_to_goal = doubleField(j, "min_distance_to_goal");
  if (j.has("first_step_within_success") && !j.at("first_step_within_success").isNull())
    r.first_step_within_success = countField(j, "first_step_within_success");
  if (j.has("goal_in_view_within_success")) r.goal_in_view_within_success = boolField(j, "goal_in_view_within_success");
  r.stop_called = boolField(j, "stop_called");
  r.steps = countField(j, "steps");
  r.collisions = countField(j, "collisions");
  r.wall_seconds = doubleField(j, "wall_seconds");

  if (r.spl < 0.0 || r.spl > 1.0) fail("field 'spl' must be in [0, 1], got {}", r.spl);
  if (r.success != (r.termination == Termination::Success)) {
    fail("field 'success' is {} but termination is '{}'", r.success,
         terminationName(r.termination));
  }
  if (!r.success && r.spl != 0.0) fail("field 'spl' is {} for a failed episode (must be 0)", r.spl);
  if (r.success && !r.stop_called) fail("field 'success' is true but 'stop_called' is false");
  if (r.min_distance_to_goal < 0.0) fail("field 'min_distance_to_goal' must not be negative, got {}", r.min_distance_to_goal);
  if (r.first_step_within_success > r.steps)
    fail("field 'first_step_within_success' is {} but the episode took {} steps", r.first_step_within_success, r.steps);
  if (r.goal_in_view_within_success && r.first_step_within_success < 0)
    fail("field 'goal_in_view_within_success' is true but 'first_step_within_success' is null");
  return r;
}

bool sameRecord(const EpisodeResult& a, const EpisodeResult& b) {
  return a.episode_id == b.episode_id && a.scene_id == b.scene_id && a.path_type == b.path_type &&
         a.difficulty == b.difficulty && a.agent == b.agent && a.success == b.success &&
         sameDouble(a.spl, b.spl) && a.termination == b.termination && a.message == b.message &&
         sameDouble(a.length_shortest, b.length_shortest) &&
         sameDouble(a.path_length, b.path_length) &&
         sameDouble(a.final_distance_to_goal, b.final_distance_to_goal) &&
         sameDouble(a.final_geodesic_to_goal, b.final_geodesic_to_goal) &&
         sameDouble(a.min_distance_to_goal, b.min_distance_to_goal) &&
         a.first_step_within_success == b.first_step_within_success &&
         a.goal_in_view_within_success == b.goal_in_view_within_success &&
         a.stop_called == b.stop_called && a.steps == b.steps && a.collisions == b.collisions &&
         sameDouble(a.wall_seconds, b.wall_seconds);
}

}  // namespace navbench::metrics
