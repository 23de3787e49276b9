// Rules of FeudalNav's training pipeline that only a subprocess reached
// before: the choice of the clusters' alpha_c, and goal calibration refusing
// a test home.
#include "agents/feudalnav/train/ClusterDemos.h"
#include "agents/feudalnav/train/GoalCalibration.h"
#include "agents/feudalnav/train/RecognitionBench.h"
#include "core/Error.h"
#include "scenes/HomeGenerator.h"
#include "scenes/MeshExporter.h"
#include "scenes/SceneSet.h"
#include "metrics/MetricsFixtures.h"

#include <gtest/gtest.h>

#include <cmath>

#include <fstream>
#include <string>
#include <vector>

namespace navbench::feudalnav {
namespace {

TEST(ChooseAlpha, NearestThePapersRateAmongThePureEnough) {
  // The paper: 23 clusters per 315 frames, at purity >= 0.9.
  const std::vector<AlphaCandidate> sweep = {
      {0.2, 10.0, 0.99},  // |10 - 23| = 13
      {0.3, 20.0, 0.95},  // 3: the nearest pure one
      {0.4, 23.0, 0.85},  // exact rate, too impure
      {0.5, 27.0, 0.91},  // 4
  };
  bool met = false;
  EXPECT_EQ(chooseAlpha(sweep, &met), 1u);
  EXPECT_TRUE(met);
  // Equal distances: the first.
  bool met2 = false;
  EXPECT_EQ(chooseAlpha({{0.3, 20.0, 0.95}, {0.5, 26.0, 0.95}}, &met2), 0u);
  // None pure enough: the purest, and met is false.
  bool met3 = true;
  EXPECT_EQ(chooseAlpha({{0.2, 23.0, 0.5}, {0.3, 40.0, 0.8}, {0.4, 60.0, 0.7}}, &met3), 1u);
  EXPECT_FALSE(met3);
  bool met4 = true;
  EXPECT_THROW(chooseAlpha({}, &met4), Error);
}

TEST(GoalCalibration, RefusesATestHomeWhateverItsName) {
  testing::ScratchDir dir("goal_calibration_test_home");
  const scenes::SceneSetEntry e = scenes::sceneSet("test", 1).front();
  // A test home under a train home's name.
  scenes::writeGlb(scenes::generateHome(e.seed, e.name).scene, (dir.path() / "train_000.glb").string());
  GoalCalibrationRequest r;
  r.scenes = dir.path().string();
  r.hlm_dir = NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/hlm";
  r.out = (dir.path() / "goal_calibration.json").string();
  r.episodes = 6;
  try {
    calibrateGoal(r);
    FAIL() << "a test home was calibrated on";
  } catch (const Error& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("train_000.glb"), std::string::npos) << what;
    EXPECT_NE(what.find("is a home of the test set"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(r.out));
}

// The first train home written into DIR/homes, and a sample request over
// the trajectories under DIR/traj (one torch thread, every `every`-th pose).
GoalSampleRequest recordedRequest(const testing::ScratchDir& dir, const scenes::SceneSetEntry& home, int every) {
  std::filesystem::create_directories(dir.path() / "homes");
  scenes::writeGlb(scenes::generateHome(home.seed, home.name).scene,
                   (dir.path() / "homes" / (home.name + ".glb")).string());
  GoalSampleRequest q;
  q.scenes = (dir.path() / "homes").string();
  q.hlm_dir = NAVBENCH_SOURCE_DIR "/models/feudalnav-cpu/hlm";
  q.homes = 1;
  q.threads = 1;
  q.trajectories = (dir.path() / "traj").string();
  q.every = every;
  return q;
}

// Frames at the poses of recorded trajectories (`eval --trajectories`'
// JSON): every `every`-th pose, labelled by its distance and heading to the
// trajectory's goal; a trajectory of a home not given is refused by name.
TEST(GoalSamples, FromRecordedTrajectoriesEveryNthPose) {
  testing::ScratchDir dir("goal_samples_recorded");
  const scenes::SceneSetEntry e = scenes::sceneSet("train", 1).front();
  const GoalSampleRequest q = recordedRequest(dir, e, 2);
  const auto trajectory = [&](const std::string& scene, const std::string& file) {
    // Goal at (1, 0, 1) facing yaw 0; poses 1 m east-north of it (0.6, 0.8),
    // 2 m, 3 m and 4 m along the same line, each turned 30 degrees.
    std::string steps;
    for (int k = 1; k <= 4; ++k)
      steps += std::string(k > 1 ? "," : "") + "{\"step\":" + std::to_string(k - 1) + ",\"position\":[" +
               std::to_string(1.0 + 0.6 * k) + ",0," + std::to_string(1.0 + 0.8 * k) +
               "],\"yaw_deg\":30,\"action\":null,\"collided\":false}";
    std::filesystem::create_directories(dir.path() / "traj" / "straight_easy");
    std::ofstream(dir.path() / "traj" / "straight_easy" / file)
        << "{\"episode_id\":\"x\",\"scene_id\":\"" << scene << "\",\"goal\":{\"position\":[1,0,1],\"yaw_deg\":0},"
        << "\"steps\":[" << steps << "]}\n";
  };
  trajectory(e.name + ".glb", "a.json");
  trajectory(e.name + ".glb", "b.json");
  const GoalSampleSet set = collectGoalSamples(q);
  ASSERT_EQ(set.samples.size(), 4u);  // poses 1 and 3 of each
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(set.samples[i].distance, i % 2 == 0 ? 1.0 : 3.0, 1e-5) << i;
    EXPECT_NEAR(set.samples[i].heading_deg, 30.0, 1e-4) << i;
    EXPECT_EQ(set.samples[i].episode, i / 2) << i;
  }
  trajectory("train_009.glb", "c.json");
  try {
    collectGoalSamples(q);
    FAIL() << "a trajectory of another home was sampled";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("scene_id"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("c.json"), std::string::npos) << err.what();
  }
}

// With goal_pose, a frame that matches its goal carries the goal camera's
// distance estimated from the match (GoalPose.h): 0 at the goal's own
// pose, the step back from 0.3 m behind it; without goal_pose, none.
TEST(GoalSamples, CarryTheGoalsEstimatedDistance) {
  testing::ScratchDir dir("goal_samples_pose");
  const scenes::SceneSetEntry e = scenes::sceneSet("train", 1).front();
  GoalSampleRequest q = recordedRequest(dir, e, 1);
  std::filesystem::create_directories(dir.path() / "traj" / "straight_easy");
  // The goal at (1, 0, 1) looks along -Z (yaw 0); 0.3 m behind it is +Z.
  std::ofstream(dir.path() / "traj" / "straight_easy" / "a.json")
      << "{\"episode_id\":\"x\",\"scene_id\":\"" << e.name << ".glb\",\"goal\":{\"position\":[1,0,1],\"yaw_deg\":0},"
      << "\"steps\":[{\"step\":0,\"position\":[1,0,1],\"yaw_deg\":0,\"action\":null,\"collided\":false},"
      << "{\"step\":1,\"position\":[1,0,1.3],\"yaw_deg\":0,\"action\":null,\"collided\":false}]}\n";
  std::ofstream(dir.path() / "traj" / "straight_easy" / "b.json")  // a second walk: the sampler needs two
      << "{\"episode_id\":\"y\",\"scene_id\":\"" << e.name << ".glb\",\"goal\":{\"position\":[1,0,1],\"yaw_deg\":0},"
      << "\"steps\":[{\"step\":0,\"position\":[1,0,1],\"yaw_deg\":0,\"action\":null,\"collided\":false}]}\n";
  const GoalSampleSet without = collectGoalSamples(q);
  ASSERT_EQ(without.samples.size(), 3u);
  for (const GoalSample& smp : without.samples) EXPECT_TRUE(std::isinf(smp.pose_distance));
  q.goal_pose = true;
  const GoalSampleSet set = collectGoalSamples(q);
  ASSERT_EQ(set.samples.size(), 3u);
  ASSERT_GT(set.samples[0].own.inliers, 0);  // the goal's own view
  EXPECT_LT(set.samples[0].pose_distance, 0.1);
  ASSERT_GT(set.samples[1].own.inliers, 0);
  EXPECT_NEAR(set.samples[1].pose_distance, 0.3, 0.15);
}

}  // namespace
}  // namespace navbench::feudalnav

// The recognition bench's figures on four hand-built frames (alpha_m 0.7,
// psi 0.85, stop depth 1 m, no gate):
//   A 0.3 m, heading 10: conf 0.9 at 0.5 m depth      -> stops (true)
//   B 0.8 m, heading 100: conf 0.2                    -> no stop (missed)
//   C 1.5 m: conf 0.9 at 0.8 m                        -> stops (false, own)
//   D 2.5 m: conf 0.1; its foreign goal conf 0.95 at 0.5 m -> stops (false, foreign)
// precision 1 / 3, recall 1 / 2; stop rates by band 1, 0, 1, 0 and 1 on foreign
// goals; recall 1 facing within 45 degrees, 0 beyond 90.
TEST(RecognitionBench, FiguresOfHandBuiltFrames) {
  using namespace navbench::feudalnav;
  const auto evidence = [](double conf, double depth, int inliers) {
    GoalEvidence e;
    e.confidence = conf;
    e.median_depth = depth;
    e.area_ratio = 0.1;
    e.inliers = inliers;
    return e;
  };
  std::vector<GoalSample> s(4);
  s[0].distance = 0.3, s[0].heading_deg = 10, s[0].own = evidence(0.9, 0.5, 40);
  s[1].distance = 0.8, s[1].heading_deg = 100, s[1].own = evidence(0.2, 3.0, 14);
  s[2].distance = 1.5, s[2].own = evidence(0.9, 0.8, 30);
  s[3].distance = 2.5, s[3].own = evidence(0.1, 4.0, 5);
  s[3].foreign = evidence(0.95, 0.5, 25);
  s[3].foreign_same_home = true;
  s[2].other_home = evidence(0.1, 3.0, 9);  // aliasing only: not a negative of the classifier
  s[1].episode = 2, s[2].episode = 1, s[3].episode = 1;
  GoalConfig g;
  g.alpha_m = 0.7;
  g.psi = 0.85;
  g.stop_depth_m = 1.0;
  g.gate = 2.0;
  const nlohmann::ordered_json f = recognitionFigures(s, g);
  EXPECT_EQ(f["positives"], 2);
  EXPECT_EQ(f["true_stops"], 1);
  EXPECT_EQ(f["false_stops_own"], 1);
  EXPECT_EQ(f["false_stops_foreign"], 1);
  EXPECT_DOUBLE_EQ(f["precision"].get<double>(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(f["recall"].get<double>(), 0.5);
  const std::vector<double> rates{1.0, 0.0, 1.0, 0.0};
  for (size_t b = 0; b < rates.size(); ++b) EXPECT_DOUBLE_EQ(f["by_distance"][b]["stop_rate"].get<double>(), rates[b]) << b;
  EXPECT_TRUE(f["by_distance"][4]["stop_rate"].is_null());  // nothing beyond 3 m
  EXPECT_EQ(f["by_distance"][5]["band"], "foreign goal");
  EXPECT_DOUBLE_EQ(f["by_distance"][5]["stop_rate"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(f["by_heading_within_radius"][0]["recall"].get<double>(), 1.0);
  EXPECT_TRUE(f["by_heading_within_radius"][1]["recall"].is_null());
  EXPECT_DOUBLE_EQ(f["by_heading_within_radius"][2]["recall"].get<double>(), 0.0);
  EXPECT_EQ(f["aliasing_inliers"]["same_place_0-0.5m"]["max"], 40);
  EXPECT_EQ(f["aliasing_inliers"]["other_place_same_home"]["p50"], 25);
  EXPECT_EQ(f["aliasing_inliers"]["other_home"]["frames"], 1);
  EXPECT_EQ(f["aliasing_inliers"]["other_home"]["max"], 9);
  EXPECT_EQ(f["negatives_foreign"], 1);
  // B, the one miss within the radius, fails on confidence (0.2 < 0.7).
  EXPECT_EQ(f["misses_within_radius"]["below_alpha_m"], 1);
  EXPECT_EQ(f["misses_within_radius"]["depth_and_area_tests"], 0);
  // The curve: at alpha_m 0 frame B still does not stop (depth 3 m, area 0.1),
  // nor D's own view; at 1.0 nothing stops (no precision, recall 0).
  EXPECT_DOUBLE_EQ(f["pr_curve"][0][2].get<double>(), 0.5);
  EXPECT_TRUE(f["pr_curve"][50][1].is_null());
  EXPECT_DOUBLE_EQ(f["pr_curve"][50][2].get<double>(), 0.0);
  // Walks: A alone (walk 0) stops within 1 m; C then D (walk 1) first stop
  // at C, 1.5 m away; B alone (walk 2) never stops.
  EXPECT_EQ(f["walks"]["walks"], 3);
  EXPECT_DOUBLE_EQ(f["walks"]["first_stop_within_radius"].get<double>(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(f["walks"]["first_stop_beyond_radius"].get<double>(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(f["walks"]["never_stops"].get<double>(), 1.0 / 3.0);
}
