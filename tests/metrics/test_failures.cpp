// Failure accounting: one hand-built record per class, and the fractions of
// a hand-counted set of splits.
#include "metrics/Failures.h"
#include "core/Error.h"
#include "metrics/MetricsFixtures.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace navbench::metrics;
using navbench::testing::record;

namespace {

/// A failed record that came `min_d` m close (first within 1 m at `first`, -1 never).
EpisodeResult failed(Termination t, double min_d, int first, bool in_view, Difficulty d = Difficulty::Easy) {
  EpisodeResult r = record("a", PathType::Straight, d, "1", false, 0.0);
  r.termination = t;
  r.stop_called = t == Termination::StoppedFar;
  r.steps = 50;
  r.min_distance_to_goal = min_d;
  r.first_step_within_success = first;
  r.goal_in_view_within_success = in_view;
  return r;
}

}  // namespace

TEST(Failures, EachHandBuiltEpisodeFallsInItsClass) {
  EpisodeResult ok = record("a", PathType::Straight, Difficulty::Easy, "1", true, 0.8);
  ok.min_distance_to_goal = 0.4;
  ok.first_step_within_success = 30;
  EXPECT_EQ(classifyEpisode(ok), FailureClass::Success);
  EXPECT_EQ(classifyEpisode(failed(Termination::StoppedFar, 1.6, -1, false)), FailureClass::StoppedAway);
  // Within 1 m facing the goal, then it timed out, or stopped later too far: recognition.
  EXPECT_EQ(classifyEpisode(failed(Termination::Timeout, 0.7, 12, true)), FailureClass::RecognitionMiss);
  EXPECT_EQ(classifyEpisode(failed(Termination::StoppedFar, 0.9, 20, true)), FailureClass::RecognitionMiss);
  EXPECT_EQ(classifyEpisode(failed(Termination::Timeout, 0.95, 40, false)), FailureClass::NearNotFacing);
  EXPECT_EQ(classifyEpisode(failed(Termination::Timeout, 2.5, -1, false)), FailureClass::ExplorationMiss);
  EXPECT_EQ(classifyEpisode(failed(Termination::AgentError, 3.0, -1, false)), FailureClass::Error);
  EpisodeResult invalid = failed(Termination::InvalidEpisode, 0.0, -1, false);
  invalid.min_distance_to_goal = std::nan("");
  EXPECT_EQ(classifyEpisode(invalid), FailureClass::Error);  // no accounting needed
  // A record from before failure accounting is named, not guessed.
  EpisodeResult old = failed(Termination::Timeout, 0.0, -1, false);
  old.min_distance_to_goal = std::nan("");
  old.episode_id = "17";
  try {
    classifyEpisode(old);
    FAIL() << "an unmeasured record was classed";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("episode 17"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("min_distance_to_goal"), std::string::npos) << e.what();
  }
}

TEST(Failures, CountsPerSplitAndMeansOfTheSplits) {
  // straight/easy: 4 episodes = 1 success, 2 recognition misses, 1 exploration miss.
  // straight/hard: 1 stopped away. curved/medium: 1 near-not-facing. Agent "b": 1 error.
  EpisodeResult ok = record("a", PathType::Straight, Difficulty::Easy, "1", true, 0.8);
  ok.min_distance_to_goal = 0.4;
  ok.first_step_within_success = 30;
  std::vector<EpisodeResult> rs{ok, failed(Termination::Timeout, 0.7, 12, true),
                                failed(Termination::StoppedFar, 0.9, 20, true),
                                failed(Termination::Timeout, 2.5, -1, false),
                                failed(Termination::StoppedFar, 1.6, -1, false, Difficulty::Hard)};
  EpisodeResult curved = failed(Termination::Timeout, 0.95, 40, false, Difficulty::Medium);
  curved.path_type = PathType::Curved;
  rs.push_back(curved);
  EpisodeResult b = failed(Termination::AgentError, 3.0, -1, false);
  b.agent = "b";
  rs.push_back(b);
  const std::vector<FailureBreakdown> bs = failureBreakdowns(rs);
  ASSERT_EQ(bs.size(), 2u);
  EXPECT_EQ(bs[0].agent, "a");
  const FailureCounts& easy = bs[0].splits[0];
  EXPECT_EQ(easy.total, 4);
  EXPECT_EQ(easy.count[static_cast<size_t>(FailureClass::RecognitionMiss)], 2);
  EXPECT_DOUBLE_EQ(easy.fraction(FailureClass::Success), 0.25);
  EXPECT_EQ(bs[0].splits[2].total, 1);  // straight/hard
  EXPECT_EQ(bs[0].splits[4].total, 1);  // curved/medium
  // Straight's mean is over its two non-empty splits: (0.5 + 0) / 2 recognition, (0 + 1) / 2 stopped away.
  EXPECT_DOUBLE_EQ(bs[0].meanFraction(FailureClass::RecognitionMiss, PathType::Straight), 0.25);
  EXPECT_DOUBLE_EQ(bs[0].meanFraction(FailureClass::StoppedAway, PathType::Straight), 0.5);
  EXPECT_DOUBLE_EQ(bs[0].meanFraction(FailureClass::NearNotFacing, PathType::Curved), 1.0);
  // All three splits: near-not-facing (0 + 0 + 1) / 3; every mean sums to 1.
  EXPECT_DOUBLE_EQ(bs[0].meanFraction(FailureClass::NearNotFacing, PathType::Straight, true), 1.0 / 3.0);
  double sum = 0.0;
  for (FailureClass c : kFailureClasses) sum += bs[0].meanFraction(c, PathType::Straight, true);
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(bs[1].splits[0].fraction(FailureClass::Error), 1.0);

  const nlohmann::json j = nlohmann::json::parse(failureTableJson(bs));
  EXPECT_EQ(j["agents"][0]["splits"]["straight/easy"]["episodes"], 4);
  EXPECT_DOUBLE_EQ(j["agents"][0]["splits"]["straight/easy"]["recognition_miss"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["agents"][0]["straight"]["stopped_away"].get<double>(), 0.5);
  EXPECT_FALSE(j["agents"][0]["splits"].contains("curved/easy"));  // empty splits are left out
  const std::string text = failureTableText(bs);
  EXPECT_NE(text.find("straight/easy"), std::string::npos) << text;
  EXPECT_NE(text.find("recognition_miss"), std::string::npos) << text;
  EXPECT_NE(text.find("50.0"), std::string::npos) << text;
}
