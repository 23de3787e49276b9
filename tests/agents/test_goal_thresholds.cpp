// The goal thresholds chosen from calibration samples (GoalThresholds.h),
// against thresholds worked out by hand for small sample sets.
#include "agents/feudalnav/GoalThresholds.h"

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

}  // namespace
}  // namespace navbench::feudalnav
