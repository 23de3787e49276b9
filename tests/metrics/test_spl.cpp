// Success and SPL on hand-computed cases (NRNS protocol: STOP within 1.0 m,
// inclusive; SPL = S * l / max(l, p)).
#include "metrics/Spl.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace navbench::metrics;

namespace {
EpisodeEnd end(Point3 final_position, Point3 goal, bool stop, double l, double p) {
  EpisodeEnd e;
  e.final_position = final_position;
  e.goal_position = goal;
  e.stop_called = stop;
  e.length_shortest = l;
  e.path_length = p;
  return e;
}
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST(Spl, EuclideanDistanceIsThreeDimensional) {
  EXPECT_DOUBLE_EQ(euclideanDistance({1, 2, 3}, {4, 6, 3}), 5.0);
  EXPECT_DOUBLE_EQ(euclideanDistance({0, 0, 0}, {2, 3, 6}), 7.0);
}

TEST(Spl, StopInsideRadiusWithShortWalkHasSplOne) {
  // p (1.5) < l (2.0): the agent stopped 0.5 m short of the goal. SPL = 2/max(2, 1.5) = 1.
  const EpisodeScore s = scoreEpisode(end({0, 0, 0}, {0.5, 0, 0}, true, 2.0, 1.5));
  EXPECT_TRUE(s.success);
  EXPECT_EQ(s.termination, Termination::Success);
  EXPECT_DOUBLE_EQ(s.final_distance_to_goal, 0.5);
  EXPECT_DOUBLE_EQ(s.spl, 1.0);
}

TEST(Spl, LongerWalkScalesSpl) {
  // l = 3, p = 4.5: SPL = 3 / 4.5 = 2/3.
  const EpisodeScore s = scoreEpisode(end({1, 0, 1}, {1, 0, 1.2}, true, 3.0, 4.5));
  EXPECT_TRUE(s.success);
  EXPECT_NEAR(s.spl, 2.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(splValue(true, 4.0, 10.0), 0.4);
}

TEST(Spl, StopAtExactlyOneMeterSucceeds) {
  // NRNS: dist_to_goal <= 1.0. Goal exactly 1.0 m away (exact in binary).
  const EpisodeScore s = scoreEpisode(end({0, 0, 0}, {0, 0, -1.0}, true, 4.0, 5.0));
  EXPECT_DOUBLE_EQ(s.final_distance_to_goal, 1.0);
  EXPECT_TRUE(s.success);
  EXPECT_DOUBLE_EQ(s.spl, 0.8);  // 4 / max(4, 5)
  EXPECT_TRUE(isSuccess(true, 1.0));
  EXPECT_FALSE(isSuccess(true, std::nextafter(1.0, 2.0)));
}

TEST(Spl, HeightCountsInTheDistance) {
  // 0.9 m up and 0.5 m across: sqrt(0.81 + 0.25) = 1.0296 m > 1 m.
  const EpisodeScore s = scoreEpisode(end({0, 0.9, 0}, {0, 0, 0.5}, true, 3.0, 3.0));
  EXPECT_NEAR(s.final_distance_to_goal, std::sqrt(1.06), 1e-12);
  EXPECT_FALSE(s.success);
  EXPECT_EQ(s.termination, Termination::StoppedFar);
  EXPECT_EQ(s.spl, 0.0);
}

TEST(Spl, FailureGivesSplZero) {
  // At the goal but never called STOP: timeout, SPL 0.
  const EpisodeScore timeout = scoreEpisode(end({0, 0, 0}, {0.1, 0, 0}, false, 2.0, 2.0));
  EXPECT_FALSE(timeout.success);
  EXPECT_EQ(timeout.termination, Termination::Timeout);
  EXPECT_EQ(timeout.spl, 0.0);
  // Stopped 3 m away.
  const EpisodeScore far = scoreEpisode(end({0, 0, 0}, {3, 0, 0}, true, 5.0, 1.0));
  EXPECT_EQ(far.termination, Termination::StoppedFar);
  EXPECT_EQ(far.spl, 0.0);
  EXPECT_EQ(splValue(false, 2.0, 1.0), 0.0);
}

TEST(Spl, AgentErrorIsAFailureEvenAtTheGoal) {
  EpisodeEnd e = end({0, 0, 0}, {0.2, 0, 0}, true, 2.0, 2.0);
  e.agent_error = true;
  e.agent_error_message = "policy exploded";
  const EpisodeScore s = scoreEpisode(e);
  EXPECT_EQ(s.termination, Termination::AgentError);
  EXPECT_FALSE(s.success);
  EXPECT_EQ(s.spl, 0.0);
  EXPECT_EQ(s.message, "policy exploded");
}

TEST(Spl, ZeroOrNonFiniteShortestLengthIsAnInvalidEpisode) {
  for (double l : {0.0, -1.0, kNaN, kInf}) {
    const EpisodeScore s = scoreEpisode(end({0, 0, 0}, {0.2, 0, 0}, true, l, 0.0));
    EXPECT_EQ(s.termination, Termination::InvalidEpisode) << l;
    EXPECT_FALSE(s.success) << l;
    EXPECT_EQ(s.spl, 0.0) << l;
    EXPECT_NE(s.message.find("length_shortest"), std::string::npos) << s.message;
    EXPECT_FALSE(isValidShortestLength(l));
    EXPECT_THROW(splValue(true, l, 1.0), navbench::Error) << l;
  }
  const EpisodeScore goal = scoreEpisode(end({0, 0, 0}, {kNaN, 0, 0}, true, 2.0, 1.0));
  EXPECT_EQ(goal.termination, Termination::InvalidEpisode);
}

TEST(Spl, SimulatorFaultsThrow) {
  EXPECT_THROW(scoreEpisode(end({kNaN, 0, 0}, {0, 0, 0}, true, 2.0, 1.0)), navbench::Error);
  EXPECT_THROW(scoreEpisode(end({0, 0, 0}, {0, 0, 0}, true, 2.0, kNaN)), navbench::Error);
  EXPECT_THROW(scoreEpisode(end({0, 0, 0}, {0, 0, 0}, true, 2.0, -0.5)), navbench::Error);
  EXPECT_THROW(splValue(true, 2.0, kInf), navbench::Error);
}

TEST(Spl, ApplyScoreMakesAConsistentRecord) {
  EpisodeResult r;
  r.agent = "oracle";
  r.episode_id = "7";
  r.scene_id = "home_03";
  const EpisodeEnd e = end({0, 0, 0}, {0, 0, 0.6}, true, 2.0, 2.5);
  applyScore(r, e, scoreEpisode(e));
  EXPECT_TRUE(r.success);
  EXPECT_DOUBLE_EQ(r.spl, 0.8);
  EXPECT_DOUBLE_EQ(r.final_distance_to_goal, 0.6);
  EXPECT_TRUE(r.stop_called);
  EXPECT_DOUBLE_EQ(r.path_length, 2.5);
  // What the evaluator writes must pass the reader's validation.
  EXPECT_TRUE(sameRecord(parseEpisodeResult(toJsonLine(r)), r));

  const EpisodeResult bad = invalidEpisodeResult("oracle", PathType::Curved, Difficulty::Hard,
                                                 "home_09", "12", 0.0, "scene not found");
  EXPECT_EQ(bad.termination, Termination::InvalidEpisode);
  EXPECT_FALSE(bad.countsInMetrics());
  EXPECT_TRUE(sameRecord(parseEpisodeResult(toJsonLine(bad)), bad));
}
