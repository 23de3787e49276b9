// FeudalNav's lower tiers without torch: the agent's options and Table 2's
// rows, the inputs WayNet and the Cl worker read, and the goal stop rule on
// images with a known answer (a goal seen again, an unrelated view).
#include "agents/feudalnav/FeudalNavConfig.h"
#include "agents/feudalnav/GoalMatch.h"
#include "agents/feudalnav/WayNetView.h"

#include "core/Error.h"
#include "core/SeededRng.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <set>

namespace navbench::feudalnav {
namespace {
using namespace navbench::perception;

TEST(FeudalNavConfig, InputsHaveThePapersChannels) {
  EXPECT_EQ(wayNetChannels(WayNetInput::Rgb), 3);
  EXPECT_EQ(wayNetChannels(WayNetInput::Rgbd), 4);
  EXPECT_EQ(wayNetChannels(WayNetInput::Rgbd3), 12);
  EXPECT_EQ(wayNetChannels(WayNetInput::RgbdM), 7);  // the paper's 7-channel conv1
  EXPECT_EQ(wayNetChannels(WayNetInput::Rgbd3M), 15);
  for (const char* name : {"rgb", "rgbd", "3rgbd", "rgbd-m", "3rgbd-m"})
    EXPECT_STREQ(wayNetInputName(parseWayNetInput(name)), name);
  EXPECT_THROW(parseWayNetInput("rgbdm"), Error);
  EXPECT_THROW(parseWorker("classifier"), Error);
  EXPECT_THROW(parseMapChoice("B"), Error);
  EXPECT_FALSE(parseMapChoice("none").has_value());
  EXPECT_EQ(wayNetDirName(MpmVariant::Heat, WayNetInput::RgbdM), "waynet-H-rgbd-m");
}

TEST(FeudalNavConfig, TableTwoHasElevenDistinctRowsEndingWithTheFullAgent) {
  const auto& rows = ablationRows();
  ASSERT_EQ(rows.size(), 11u);
  std::set<std::string> names;
  for (const auto& r : rows) {
    names.insert(r.configName());
    EXPECT_EQ(wayNetUsesMap(r.waynet), r.map.has_value()) << r.configName();
  }
  EXPECT_EQ(names.size(), 11u);
  EXPECT_EQ(rows[9].configName(), "H-rgbd-m-cl");
}

TEST(FeudalNavConfig, PresetsAndGoalConfigRoundTripAndRejectBadFields) {
  const WayNetPreset p = wayNetPreset("cpu");
  EXPECT_EQ(wayNetPresetFromJson(wayNetPresetJson(p)).resnet_width, p.resnet_width);
  nlohmann::json j = wayNetPresetJson(p);
  j["widht"] = 3;
  EXPECT_THROW(wayNetPresetFromJson(j), Error);
  GoalConfig g;
  g.alpha_m = 0.25;
  EXPECT_DOUBLE_EQ(goalConfigFromJson(goalConfigJson(g)).alpha_m, 0.25);
  nlohmann::json bad = goalConfigJson(g);
  bad["psi"] = 1.5;
  EXPECT_THROW(goalConfigFromJson(bad), Error);
  bad["psi"] = "high";
  EXPECT_THROW(goalConfigFromJson(bad), Error);
  EXPECT_FALSE(goalConfigJson(g).contains("pose_stop_m"));  // none calibrated: as before it existed
  nlohmann::json pose = goalConfigJson(g);
  pose["pose_stop_m"] = -0.5;
  try {
    goalConfigFromJson(pose);
    ADD_FAILURE() << "a negative pose_stop_m was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pose_stop_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(wayNetPreset("gpu"), Error);
}

TEST(FeudalNavConfig, TheWayNetHeadIsWrittenOnlyForAHeatmap) {
  WayNetPreset p = wayNetPreset("cpu");
  EXPECT_EQ(p.head, "regression");
  EXPECT_FALSE(wayNetPresetJson(p).contains("head"));  // presets written before heads read the same
  EXPECT_FALSE(wayNetPresetJson(p).contains("grid_cols"));
  p.head = "heatmap";
  p.grid_cols = 16;
  p.grid_rows = 12;
  p.sigma_cells = 1.5;
  const nlohmann::json j = wayNetPresetJson(p);
  EXPECT_EQ(j.at("head"), "heatmap");
  const WayNetPreset back = wayNetPresetFromJson(j);
  EXPECT_EQ(back.head, "heatmap");
  EXPECT_EQ(back.grid_cols, 16);
  EXPECT_EQ(back.grid_rows, 12);
  EXPECT_DOUBLE_EQ(back.sigma_cells, 1.5);
  nlohmann::json bad = j;
  bad["head"] = "mdn";
  try {
    wayNetPresetFromJson(bad);
    ADD_FAILURE() << "an unknown head was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("head 'mdn'"), std::string::npos) << e.what();
  }
  bad = j;
  bad["grid_rows"] = 1;
  EXPECT_THROW(wayNetPresetFromJson(bad), Error);
  bad = j;
  bad["sigma_cells"] = 0.0;
  EXPECT_THROW(wayNetPresetFromJson(bad), Error);
}

TEST(FeudalNavConfig, TheGoalMatcherIsWrittenOnlyWhereItIsNotTheFormatOneMatcher) {
  GoalConfig g;
  const nlohmann::json plain = goalConfigJson(g);
  EXPECT_FALSE(plain.contains("detector"));
  EXPECT_FALSE(plain.contains("filter"));
  EXPECT_FALSE(plain.contains("inlier_saturation"));
  g.detector = "akaze";
  g.filter = "gms";
  g.inlier_saturation = 30;
  const GoalConfig back = goalConfigFromJson(goalConfigJson(g));
  EXPECT_EQ(back.detector, "akaze");
  EXPECT_EQ(back.filter, "gms");
  EXPECT_EQ(back.inlier_saturation, 30);
  const perception::KeypointMatcherConfig k = goalMatcherConfig(back);
  EXPECT_EQ(k.detector, perception::Detector::Akaze);
  EXPECT_EQ(k.filter, perception::MatchFilter::Gms);
  EXPECT_EQ(k.inlier_saturation, 30);
  for (const auto& [key, value] : {std::pair<const char*, nlohmann::json>{"detector", "surf"}, {"filter", "lowe"},
                                   {"inlier_saturation", 0}}) {
    nlohmann::json bad = goalConfigJson(g);
    bad[key] = value;
    try {
      goalConfigFromJson(bad);
      ADD_FAILURE() << key << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(WayNetView, PacksFramesDepthAndMapInOrder) {
  constexpr int W = 4, H = 2, P = W * H;
  std::vector<float> newest(4 * P), older(4 * P);
  for (int i = 0; i < 4 * P; ++i) {
    newest[static_cast<size_t>(i)] = i < 3 * P ? 0.5f : 5.0f;    // depth 5 m -> 0.5
    older[static_cast<size_t>(i)] = i < 3 * P ? 0.25f : 20.0f;   // depth 20 m -> clipped to 1
  }
  cv::Mat view(H, W, CV_8UC3, cv::Scalar(255, 0, 51));
  const float* frames[3] = {newest.data(), older.data(), older.data()};
  std::vector<float> out(static_cast<size_t>(wayNetChannels(WayNetInput::Rgbd3M) * P));
  packWayNetInput(WayNetInput::Rgbd3M, frames, view, W, H, out.data());
  EXPECT_FLOAT_EQ(out[0], 0.5f);
  EXPECT_FLOAT_EQ(out[3 * P], 0.5f);      // newest depth
  EXPECT_FLOAT_EQ(out[4 * P], 0.25f);     // older RGB
  EXPECT_FLOAT_EQ(out[7 * P], 1.0f);      // older depth, clipped
  EXPECT_FLOAT_EQ(out[12 * P], 1.0f);     // map R
  EXPECT_FLOAT_EQ(out[13 * P], 0.0f);     // map G
  EXPECT_FLOAT_EQ(out[14 * P], 0.2f);     // map B
  std::vector<float> rgb(static_cast<size_t>(3 * P));
  packWayNetInput(WayNetInput::Rgb, frames, cv::Mat(), W, H, rgb.data());
  EXPECT_FLOAT_EQ(rgb.back(), 0.5f);
  EXPECT_THROW(packWayNetInput(WayNetInput::RgbdM, frames, cv::Mat(), W, H, out.data()), Error);
}

TEST(WayNetView, WorkerDepthIsTheAreaMeanOverTenMeters) {
  constexpr int W = 8, H = 4;
  std::vector<float> depth(W * H, 2.0f);
  for (int x = 0; x < W / 2; ++x) depth[static_cast<size_t>(x)] = 6.0f;  // first row's left half
  WorkerPreset p = workerPreset("quick");
  p.depth_width = 2;
  p.depth_height = 1;
  std::vector<float> out(2);
  packWorkerDepth(depth.data(), W, H, p, out.data());
  EXPECT_NEAR(out[0], (6.0f + 3 * 2.0f) / 4 / 10, 1e-6);  // a quarter of the left half is 6 m
  EXPECT_NEAR(out[1], 0.2f, 1e-6);
}

/// A seeded RGB texture, 640x480: matchable everywhere.
cv::Mat texture(uint64_t seed) {
  SeededRng rng(seed);
  cv::Mat img(480, 640, CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(rng.range(40, 200)), 0, 0);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 2.0);
  for (int k = 0; k < 900; ++k) {
    const cv::Point c(rng.range(0, 639), rng.range(0, 479));
    const int g = rng.range(0, 255);
    cv::circle(img, c, rng.range(2, 9), cv::Scalar(g, 255 - g, g / 2), -1, cv::LINE_AA);
  }
  return img;
}

TEST(GoalMatch, StopsOnTheGoalSeenAgainAndNotOnAnUnrelatedView) {
  GoalConfig g;
  g.alpha_m = 0.3;
  g.psi = 0.5;
  const KeypointMatcher matcher(goalMatcherConfig(g));
  const cv::Mat goal_rgb = texture(1);
  cv::Mat again;  // the goal a little to the side
  const cv::Matx23d shift(1.02, 0.0, -8.0, 0.0, 1.02, -5.0);
  cv::warpAffine(goal_rgb, again, shift, goal_rgb.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const cv::Mat far_depth(480, 640, CV_32FC1, cv::Scalar(3.0f)), near_depth(480, 640, CV_32FC1, cv::Scalar(0.8f));
  const Features goal = matcher.describe(goal_rgb);

  const GoalEvidence seen = goalEvidence(matcher, matcher.describe(again), far_depth, goal, g);
  EXPECT_GT(seen.inliers, 100);
  EXPECT_GT(seen.area_ratio, 0.5);          // matches all over the image
  EXPECT_NEAR(seen.median_depth, 3.0, 1e-6);
  EXPECT_TRUE(goalStops(seen, g));          // by the area ratio
  EXPECT_TRUE(goalOverrides(GoalEvidence{seen}, GoalConfig{}) == (seen.confidence >= 0.7));

  const GoalEvidence unrelated = goalEvidence(matcher, matcher.describe(texture(2)), near_depth, goal, g);
  EXPECT_FALSE(goalStops(unrelated, g));
  EXPECT_FALSE(goalOverrides(unrelated, g));

  // A corner of the goal: a small hull, so only the depth rule can stop.
  cv::Mat corner(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  goal_rgb(cv::Rect(0, 0, 260, 200)).copyTo(corner(cv::Rect(0, 0, 260, 200)));
  const Features part = matcher.describe(corner);
  const GoalEvidence far_part = goalEvidence(matcher, part, far_depth, goal, g);
  ASSERT_GT(far_part.inliers, 0);
  EXPECT_LT(far_part.area_ratio, 0.2);
  EXPECT_FALSE(goalStops(far_part, g));
  EXPECT_TRUE(goalStops(goalEvidence(matcher, part, near_depth, goal, g), g));  // within 1 m
  // The matched keypoints' mean lies in the corner: the override's waypoint.
  EXPECT_LT(far_part.mean_point.x, 260.0f);
  EXPECT_LT(far_part.mean_point.y, 200.0f);
}

}  // namespace
}  // namespace navbench::feudalnav
