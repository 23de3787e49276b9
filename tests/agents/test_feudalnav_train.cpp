// Rules of FeudalNav's training pipeline that only a subprocess reached
// before: the choice of the clusters' alpha_c, and goal calibration refusing
// a test home.
#include "agents/feudalnav/train/ClusterDemos.h"
#include "agents/feudalnav/train/GoalCalibration.h"
#include "core/Error.h"
#include "scenes/HomeGenerator.h"
#include "scenes/MeshExporter.h"
#include "scenes/SceneSet.h"
#include "metrics/MetricsFixtures.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace navbench::feudalnav
