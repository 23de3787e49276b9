// Trajectory pictures (`navbench eval --trajectories`) on the quick preset
// (eval_quick_data fixture): one PNG per episode run, the size of the scene's
// top-down map, with the start and goal markers where the episode says.
#include "eval/EvalRun.h"
#include "eval/TrajectoryLog.h"
#include "eval/TrajectoryPicture.h"
#include "metrics/RunLog.h"
#include "scenes/MeshLoader.h"
#include "scenes/TopDown.h"
#include "sim/ImageIO.h"

#include "eval/EvalTestData.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include <unistd.h>

using namespace navbench;
namespace fs = std::filesystem;

namespace {

const fs::path kData = navbench::testing::kEvalData;
const fs::path kScenes = navbench::testing::kEvalScenes;

fs::path episodesDir() { return navbench::testing::evalEpisodesDir(); }
fs::path freshDir(const std::string& name) { return navbench::testing::freshTestDir("traj_test", name); }

cv::Vec3b rgb(const cv::Scalar& s) {
  return {static_cast<uint8_t>(s[0]), static_cast<uint8_t>(s[1]), static_cast<uint8_t>(s[2])};
}

/// Pixels of `image` exactly of colour `c`.
int countColour(const cv::Mat& image, const cv::Scalar& c) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) n += image.at<cv::Vec3b>(y, x) == rgb(c) ? 1 : 0;
  }
  return n;
}

cv::Vec3b pixelAt(const cv::Mat& image, const scenes::TopDownTransform& t, const std::array<double, 3>& p) {
  const cv::Point2f px = t.toPixel(static_cast<float>(p[0]), static_cast<float>(p[2]));
  return image.at<cv::Vec3b>(static_cast<int>(std::floor(px.y)), static_cast<int>(std::floor(px.x)));
}

TEST(Trajectories, EvalFlagWritesOnePicturePerEpisodeWithMarkers) {
  const fs::path out = freshDir("on");
  const std::string cmd = std::string(NAVBENCH_CLI) + " eval --agent oracle --episodes '" + episodesDir().string() +
                          "' --scenes '" + kScenes.string() + "' --out '" + out.string() +
                          "' --limit 1 --threads 2 --width 32 --height 24 --progress quiet --trajectories > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  const auto records = metrics::readRunDir(out).records;
  const auto episodes = eval::loadEvalEpisodes(episodesDir().string(), kScenes.string(), 1);
  ASSERT_EQ(records.size(), episodes.size());
  ASSERT_GE(episodes.size(), 6u);  // one per split

  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(out / "trajectories")) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 2 * episodes.size());  // a picture and its steps' JSON

  std::map<std::string, scenes::TopDownTransform> transforms;  // by scene path
  for (const eval::EvalEpisode& item : episodes) {
    const auto& ep = item.episode;
    const fs::path png = eval::trajectoryPicturePath((out / "trajectories").string(), ep);
    EXPECT_EQ(png.parent_path().filename().string(),
              fmt::format("{}_{}", pathTypeName(ep.path_type), difficultyName(ep.difficulty)));
    ASSERT_TRUE(fs::is_regular_file(png)) << png;
    if (!transforms.count(item.scene_path)) {
      const sim::Scene scene = scenes::loadScene(item.scene_path);
      transforms[item.scene_path] = scenes::renderTopDown(scene, eval::trajectoryMapOptions()).transform;
    }
    const scenes::TopDownTransform& t = transforms[item.scene_path];
    const cv::Mat image = sim::readRgb(png.string());
    ASSERT_EQ(image.cols, t.width) << png;
    ASSERT_EQ(image.rows, t.height) << png;
    EXPECT_EQ(pixelAt(image, t, ep.start.position), rgb(eval::kTrajectoryStartColor)) << png;
    EXPECT_EQ(pixelAt(image, t, ep.goal.position), rgb(eval::kTrajectoryGoalColor)) << png;
    // The oracle walks beside the geodesic: both lines show.
    EXPECT_GT(countColour(image, eval::kTrajectoryWalkedColor), 0) << png;
    EXPECT_GT(countColour(image, eval::kTrajectoryShortestColor), 0) << png;

    // The steps' JSON agrees with the record: as many steps, the start where
    // the episode says, the collisions counted, and the walked length summed
    // from the positions equals the record's path length.
    const auto rec = std::find_if(records.begin(), records.end(), [&](const metrics::EpisodeResult& r) {
      return r.episode_id == ep.episode_id && r.path_type == ep.path_type && r.difficulty == ep.difficulty;
    });
    ASSERT_NE(rec, records.end());
    std::ifstream in(eval::trajectoryDataPath((out / "trajectories").string(), ep));
    const nlohmann::json j = nlohmann::json::parse(in);
    const nlohmann::json& steps = j.at("steps");
    ASSERT_EQ(steps.size(), static_cast<size_t>(rec->steps) + 1);
    EXPECT_TRUE(steps[0]["action"].is_null());
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(steps[0]["position"][k].get<double>(), ep.start.position[k], 1e-5);
    if (rec->stop_called) {
      EXPECT_EQ(steps.back()["action"], "stop");
    }
    double walked = 0.0;
    int collisions = 0;
    for (size_t k = 1; k < steps.size(); ++k) {
      double d2 = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double d = steps[k]["position"][c].get<double>() - steps[k - 1]["position"][c].get<double>();
        d2 += d * d;
      }
      walked += std::sqrt(d2);
      collisions += steps[k]["collided"].get<bool>() ? 1 : 0;
    }
    EXPECT_NEAR(walked, rec->path_length, 1e-3) << ep.episode_id;
    EXPECT_EQ(collisions, rec->collisions) << ep.episode_id;
  }
}

TEST(Trajectories, OffByDefault) {
  const fs::path out = freshDir("off");
  eval::EvalRunOptions o;
  o.agent = "random";
  o.episodes_dir = episodesDir().string();
  o.scenes_dir = kScenes.string();
  o.out = out.string();
  o.limit = 1;
  o.width = 32;
  o.height = 24;
  o.progress = navbench::Progress::Style::Quiet;
  o.fsync_each = false;
  const auto outcome = eval::runEvalToDirectory(o);
  EXPECT_FALSE(outcome.records.empty());
  EXPECT_FALSE(fs::exists(out / "trajectories"));
}

TEST(Trajectories, PicturePathIsSafeForAnyEpisodeId) {
  episodes::Episode ep;
  ep.path_type = episodes::PathType::Curved;
  ep.difficulty = episodes::Difficulty::Hard;
  ep.episode_id = "../a b/7";
  EXPECT_EQ(eval::trajectoryPicturePath("/r", ep), "/r/curved_hard/.._a_b_7.png");
}

}  // namespace
