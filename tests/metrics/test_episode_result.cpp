// EpisodeResult JSON: round trip (non-finite values included) and validation
// errors that name the field.
#include "metrics/EpisodeResult.h"
#include "core/Error.h"
#include "metrics/MetricsFixtures.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

using namespace navbench::metrics;
using navbench::testing::record;

namespace {
std::string errorOf(const nlohmann::json& j) {
  try {
    parseEpisodeResult(j.dump());
  } catch (const navbench::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(EpisodeResult, JsonRoundTripKeepsEveryField) {
  EpisodeResult r = record("oracle", PathType::Curved, Difficulty::Medium, "42", true, 0.75);
  r.message = "note with \"quotes\" and\nnewline";
  r.final_geodesic_to_goal = std::numeric_limits<double>::infinity();
  const std::string line = toJsonLine(r);
  EXPECT_EQ(line.find('\n'), std::string::npos);  // one record, one line
  const EpisodeResult back = parseEpisodeResult(line);
  EXPECT_TRUE(sameRecord(back, r));
  EXPECT_TRUE(std::isinf(back.final_geodesic_to_goal));

  r.final_geodesic_to_goal = std::nan("");
  const nlohmann::json j = nlohmann::json::parse(toJsonLine(r));
  EXPECT_TRUE(j["final_geodesic_to_goal"].is_null());
  EXPECT_TRUE(std::isnan(parseEpisodeResult(j.dump()).final_geodesic_to_goal));
}

TEST(EpisodeResult, FieldOrderAndNamesAreStable) {
  const auto j = nlohmann::ordered_json::parse(
      toJsonLine(record("random", PathType::Straight, Difficulty::Easy, "1", false, 0.0)));
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  const std::vector<std::string> expected{
      "episode_id", "scene_id", "path_type", "difficulty", "agent", "success", "spl",
      "termination", "message", "length_shortest", "path_length", "final_distance_to_goal",
      "final_geodesic_to_goal", "min_distance_to_goal", "first_step_within_success",
      "goal_in_view_within_success", "stop_called", "steps", "collisions", "wall_seconds"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(j["termination"], "timeout");
  EXPECT_EQ(j["path_type"], "straight");
}

TEST(EpisodeResult, EnumNames) {
  EXPECT_EQ(terminationName(Termination::StoppedFar), "stopped_far");
  EXPECT_EQ(terminationName(Termination::InvalidEpisode), "invalid_episode");
  EXPECT_EQ(parseTermination("agent_error"), Termination::AgentError);
  EXPECT_EQ(navbench::parseDifficulty("hard"), Difficulty::Hard);
  EXPECT_EQ(navbench::parsePathType("curved"), PathType::Curved);
  EXPECT_THROW(navbench::parsePathType("Curved"), navbench::Error);
  for (PathType p : navbench::kPathTypes) EXPECT_EQ(navbench::parsePathType(pathTypeName(p)), p);
  for (Difficulty d : navbench::kDifficulties) EXPECT_EQ(navbench::parseDifficulty(difficultyName(d)), d);
  try {
    navbench::parseDifficulty("extreme");
    FAIL() << "no error for an unknown difficulty";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'extreme' (expected one of: easy, medium, hard)"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(episodeKey("a", PathType::Curved, Difficulty::Easy, "s", "3"), "a|curved|easy|s|3");
}

TEST(EpisodeResult, IntegerEpisodeIdsAreAccepted) {
  auto j = nlohmann::json::parse(
      toJsonLine(record("a", PathType::Straight, Difficulty::Easy, "x", true, 1.0)));
  j["episode_id"] = 17;
  EXPECT_EQ(parseEpisodeResult(j.dump()).episode_id, "17");
}

TEST(EpisodeResult, ValidationNamesTheField) {
  const auto good = nlohmann::json::parse(
      toJsonLine(record("a", PathType::Straight, Difficulty::Easy, "1", true, 0.5)));
  auto j = good;
  j.erase("spl");
  EXPECT_NE(errorOf(j).find("missing field 'spl'"), std::string::npos) << errorOf(j);
  j = good;
  j["steps"] = -3;
  EXPECT_NE(errorOf(j).find("'steps'"), std::string::npos) << errorOf(j);
  j = good;
  j["success"] = "yes";
  EXPECT_NE(errorOf(j).find("'success'"), std::string::npos) << errorOf(j);
  j = good;
  j["termination"] = "crashed";
  EXPECT_NE(errorOf(j).find("'crashed'"), std::string::npos) << errorOf(j);
  j = good;
  j["spl"] = 1.5;
  EXPECT_NE(errorOf(j).find("[0, 1]"), std::string::npos) << errorOf(j);
  j = good;
  j["termination"] = "timeout";  // success true but termination timeout
  EXPECT_NE(errorOf(j).find("termination"), std::string::npos) << errorOf(j);
  j = good;
  j["success"] = false;
  j["termination"] = "stopped_far";  // spl 0.5 on a failure
  EXPECT_NE(errorOf(j).find("failed episode"), std::string::npos) << errorOf(j);
  EXPECT_NE(errorOf(nlohmann::json::array()).find("JSON object"), std::string::npos);
  EXPECT_EQ(errorOf(good), "");
}

TEST(EpisodeResult, FailureAccountingFieldsRoundTripAndOlderRecordsReadAsUnmeasured) {
  EpisodeResult r = record("a", PathType::Curved, Difficulty::Hard, "7", false, 0.0);
  r.steps = 40;
  r.min_distance_to_goal = 0.8;
  r.first_step_within_success = 12;
  r.goal_in_view_within_success = true;
  const EpisodeResult back = parseEpisodeResult(toJsonLine(r));
  EXPECT_TRUE(sameRecord(back, r));
  EXPECT_EQ(back.first_step_within_success, 12);
  r.first_step_within_success = -1;
  r.goal_in_view_within_success = false;
  const nlohmann::json never = nlohmann::json::parse(toJsonLine(r));
  EXPECT_TRUE(never["first_step_within_success"].is_null());
  EXPECT_EQ(parseEpisodeResult(never.dump()).first_step_within_success, -1);
  // A record written before the fields existed: not measured.
  auto old = never;
  for (const char* k : {"min_distance_to_goal", "first_step_within_success", "goal_in_view_within_success"}) old.erase(k);
  const EpisodeResult o = parseEpisodeResult(old.dump());
  EXPECT_TRUE(std::isnan(o.min_distance_to_goal));
  EXPECT_EQ(o.first_step_within_success, -1);
  EXPECT_FALSE(o.goal_in_view_within_success);
  // Inconsistent ones are named.
  auto j = never;
  j["goal_in_view_within_success"] = true;  // in view, yet never within the radius
  EXPECT_NE(errorOf(j).find("'goal_in_view_within_success'"), std::string::npos) << errorOf(j);
  j = never;
  j["first_step_within_success"] = 41;  // after the last step
  EXPECT_NE(errorOf(j).find("'first_step_within_success'"), std::string::npos) << errorOf(j);
  j = never;
  j["min_distance_to_goal"] = -0.5;
  EXPECT_NE(errorOf(j).find("'min_distance_to_goal'"), std::string::npos) << errorOf(j);
}
