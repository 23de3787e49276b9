// The goal thresholds chosen from calibration samples (GoalThresholds.h),
// against thresholds worked out by hand for small sample sets.
#include "agents/feudalnav/GoalThresholds.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <vector>

namespace navbench::feudalnav {
namespace {

GoalEvidence seen(double confidence, double area, double depth = 3.0) {
  GoalEvidence e;
  e.confidence = confidence;
  e.inliers = 30;
  e.area_ratio = area;
  e.median_depth = depth;
  return e;
}

GoalSample frame(double distance, GoalEvidence own = {}, std::optional<GoalEvidence> foreign = GoalEvidence{}) {
  GoalSample s;
  s.distance = distance;
  s.own = own;
  s.foreign = foreign;
  return s;
}

TEST(GoalThresholds, OverrideIsTheLowestConfidenceWithAtMostTwoPercentNegatives) {
  // 100 negatives (foreign goals), 3 of them at confidence 0.5: 3% fire
  // up to 0.50, none from 0.51.
  std::vector<GoalSample> s;
  for (int i = 0; i < 100; ++i) s.push_back(frame(2.0, {}, i < 3 ? seen(0.5, 0.2) : GoalEvidence{}));
  EXPECT_DOUBLE_EQ(chooseGoalThresholds(s).config.alpha_k, 0.51);

  // Frames whose other goal was within 3 m carry no negative: they change nothing.
  std::vector<GoalSample> absent = s;
  for (int i = 0; i < 100; ++i) absent.push_back(frame(2.0, {}, std::nullopt));
  EXPECT_DOUBLE_EQ(chooseGoalThresholds(absent).config.alpha_k, 0.51);

  // 100 more negatives that do not match: 1.5% fire, so any threshold will do.
  std::vector<GoalSample> more = s;
  for (int i = 0; i < 100; ++i) more.push_back(frame(2.0));
  EXPECT_DOUBLE_EQ(chooseGoalThresholds(more).config.alpha_k, 0.01);

  // The own goal seen from more than 3 m is a negative too (as from 2 m it is not).
  std::vector<GoalSample> own;
  for (int i = 0; i < 100; ++i) own.push_back(frame(i < 3 ? 4.0 : 2.0, i < 3 ? seen(0.8, 0.2) : GoalEvidence{}));
  EXPECT_DOUBLE_EQ(chooseGoalThresholds(own).config.alpha_k, 0.81);
}

TEST(GoalThresholds, StopHasTheMostStopsWithinOneMeterAtAtMostHalfAPercentFalse) {
  std::vector<GoalSample> s;
  // 10 frames within 1 m: confidence 0.6, the hull half the image, far depth.
  for (int i = 0; i < 10; ++i) s.push_back(frame(i < 2 ? 0.0 : 0.5, seen(0.6, 0.5)));
  // 1,000 frames beyond 1 m (each with a foreign goal that does not match:
  // 1,990 negatives), 20 of which see the goal at confidence 0.3 with a
  // large hull: 1% would stop at alpha_m <= 0.30.
  for (int i = 0; i < 990; ++i) s.push_back(frame(2.0));
  for (int i = 0; i < 20; ++i) s.push_back(frame(1.5, seen(0.3, 0.6)));
  const GoalThresholds t = chooseGoalThresholds(s);
  EXPECT_DOUBLE_EQ(t.config.alpha_m, 0.31);  // the lowest that keeps them out
  EXPECT_DOUBLE_EQ(t.config.psi, 0.10);      // and the lowest area ratio that still stops all 10
  EXPECT_DOUBLE_EQ(t.report.at("stop_recall_within_1m").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(t.report.at("false_stop_rate_beyond_1m").get<double>(), 0.0);
  EXPECT_EQ(t.report.at("stop_rate_by_distance").at("0-1m").at("frames").get<int>(), 10);
  EXPECT_EQ(t.report.at("stop_rate_by_distance").at("1-1.5m").at("frames").get<int>(), 20);
}

TEST(GoalThresholds, GateLetsNinetyEightPercentOfFramesWithinTwoMetersThrough) {
  std::vector<GoalSample> s;
  for (int i = 1; i <= 100; ++i) {
    s.push_back(frame(1.5));
    s.back().latent = i / 100.0;
  }
  s.push_back(frame(5.0));
  s.back().latent = 1.9;  // beyond 2 m: not counted
  EXPECT_DOUBLE_EQ(chooseGoalThresholds(s).config.gate, 0.99);
}

// Rollouts of ten walks, worked out by hand. Walks 0-5 see their goal from
// 3 m at confidence 0.40 before they see it from 0.5 m at 0.70; walks 6 and
// 7 see it from 0.8 m at 0.45, walk 7 beyond the latent gate; walks 8 and 9
// never match. Every match has a hull half the image and far depths.
std::vector<GoalSample> rollouts() {
  std::vector<GoalSample> s;
  auto add = [&](size_t walk, double distance, GoalEvidence e, double latent = 0.1) {
    s.push_back(frame(distance, e, std::nullopt));
    s.back().episode = walk;
    s.back().latent = latent;
  };
  for (size_t w = 0; w < 6; ++w) {
    add(w, 3.0, seen(0.40, 0.5));
    add(w, 0.5, seen(0.70, 0.5));
  }
  add(6, 0.8, seen(0.45, 0.5));
  add(7, 0.8, seen(0.45, 0.5), 0.9);
  for (size_t w = 8; w < 10; ++w) add(w, 2.0, {});
  return s;
}

TEST(GoalThresholds, FirstStopsAreCountedPerWalkBehindTheGate) {
  GoalConfig g;
  g.alpha_m = 0.30;
  g.psi = 0.10;
  g.gate = 0.5;
  const WalkOutcomes w = firstStops(rollouts(), g);
  EXPECT_EQ(w.walks, 10u);
  EXPECT_EQ(w.beyond, 6u);  // walks 0-5 stop at 3 m
  EXPECT_EQ(w.within, 1u);  // walk 6; walk 7's frame is beyond the gate
  g.alpha_m = 0.41;
  EXPECT_EQ(firstStops(rollouts(), g).within, 7u);
  EXPECT_EQ(firstStops(rollouts(), g).beyond, 0u);
}

TEST(GoalThresholds, PerEpisodeThresholdsHaveTheMostSuccessesWithinTheBudget) {
  GoalConfig current;
  current.alpha_m = 0.30;
  current.psi = 0.10;
  current.gate = 0.5;
  current.alpha_k = 0.25;
  for (double budget : {0.1, 0.6}) {
    const GoalThresholds t = chooseEpisodeThresholds(rollouts(), current, budget);
    // 0.41-0.45 keep walks 0-5 from stopping at 3 m and walk 6 stops: 7 of
    // 10; above 0.45 walk 6 never stops; up to 0.40 six stop away (and
    // only one succeeds). The hull (0.5) stops up to psi 0.50; the tie goes
    // to the strictest.
    EXPECT_DOUBLE_EQ(t.config.alpha_m, 0.45) << budget;
    EXPECT_DOUBLE_EQ(t.config.psi, 0.50) << budget;
    EXPECT_DOUBLE_EQ(t.config.alpha_k, 0.25);  // what steers the walk is kept
    EXPECT_DOUBLE_EQ(t.config.gate, 0.5);
    EXPECT_DOUBLE_EQ(t.report.at("chosen").at("first_stop_within_1m").get<double>(), 0.7);
    EXPECT_DOUBLE_EQ(t.report.at("chosen").at("first_stop_beyond_1m").get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(t.report.at("before").at("first_stop_within_1m").get<double>(), 0.1);
    EXPECT_DOUBLE_EQ(t.report.at("before").at("first_stop_beyond_1m").get<double>(), 0.6);
    // The frontier: no false stop buys 7 successes; more false stops buy fewer.
    ASSERT_EQ(t.report.at("frontier").size(), 1u);
    EXPECT_EQ(t.report.at("frontier")[0].at("first_stops_within_1m").get<int>(), 7);
  }
  EXPECT_THROW(chooseEpisodeThresholds(rollouts(), current, 1.5), Error);
  EXPECT_THROW(chooseEpisodeThresholds({}, current, 0.1), Error);
}

TEST(GoalThresholds, PoseStopKeepsTheMostSuccessesWithinTheBudget) {
  // The rollouts above, with pose estimates: walks 0-5 put the goal 1.5 m
  // away from 3 m and 0.6 m away from 0.5 m; walk 6 0.9 m away from 0.8 m.
  std::vector<GoalSample> s = rollouts();
  for (GoalSample& f : s) {
    if (f.episode < 6) f.pose_distance = f.distance < 1.0 ? 0.6 : 1.5;
    if (f.episode == 6) f.pose_distance = 0.9;
  }
  GoalConfig current;
  current.alpha_m = 0.30;
  current.psi = 0.10;
  current.gate = 0.5;
  // Without the pose: 1 success, 6 stop away. 0.3-0.5 m: nothing stops;
  // 0.6-0.8: walks 0-5 succeed; 0.9-1.4: walk 6 as well (7); from 1.5 m
  // walks 0-5 stop at 3 m again (1).
  const GoalThresholds t = choosePoseStop(s, current, 0.1);
  EXPECT_DOUBLE_EQ(t.config.pose_stop_m, 0.9);  // the smallest of the best
  EXPECT_DOUBLE_EQ(t.config.alpha_m, 0.30);     // the rule is kept
  EXPECT_DOUBLE_EQ(t.report.at("chosen").at("first_stop_within_1m").get<double>(), 0.7);
  EXPECT_DOUBLE_EQ(t.report.at("without_pose_check").at("first_stop_beyond_1m").get<double>(), 0.6);
  EXPECT_EQ(t.report.at("candidates").size(), 18u);
  EXPECT_DOUBLE_EQ(t.report.at("candidates")[0].at("first_stop_within_1m").get<double>(), 0.0);   // 0.3 m
  EXPECT_DOUBLE_EQ(t.report.at("candidates")[11].at("first_stop_within_1m").get<double>(), 0.7);  // 1.4 m
  EXPECT_DOUBLE_EQ(t.report.at("candidates")[12].at("first_stop_beyond_1m").get<double>(), 0.6);  // 1.5 m
  EXPECT_DOUBLE_EQ(choosePoseStop(s, current, 0.6).config.pose_stop_m, 0.9);  // a looser budget changes nothing here
}

}  // namespace
}  // namespace navbench::feudalnav
