// Demonstration sets through the CLI: deterministic for any thread count,
// files that read back, clear errors for test homes and broken files, the
// quality figures and click heat map of `demos stats`, the contact sheet of
// `demos show` and the LAVN folders of `demos generate --export-images`.
#include "core/Error.h"
#include "demos/ClickHeatmap.h"
#include "demos/DemoGenerator.h"
#include "demos/Trajectory.h"
#include "scenes/MeshLoader.h"
#include "sim/Simulator.h"
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include <unistd.h>

namespace navbench::demos {
namespace {

namespace fs = std::filesystem;
using navbench::testing::readJson;
using navbench::testing::runCli;

fs::path tmp(const std::string& name) {
  return fs::temp_directory_path() / ("navbench_demos_" + std::to_string(::getpid())) / name;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Three train homes on disk, generated once.
const fs::path& trainHomes() {
  static const fs::path dir = [] {
    const fs::path d = tmp("train");
    const auto r = runCli("scenes generate --set train --count 3 --out " + d.string());
    EXPECT_EQ(r.code, 0) << r.output;
    return d;
  }();
  return dir;
}

/// A quick set generated once per test process (2 threads).
const fs::path& quickSet() {
  static const fs::path dir = [] {
    const fs::path d = tmp("quick");
    const auto r = runCli("demos generate --scenes " + trainHomes().string() + " --preset quick --threads 2 --out " +
                          d.string());
    EXPECT_EQ(r.code, 0) << r.output;
    return d;
  }();
  return dir;
}

/// A simulator in train home `scene_id` rendering width x height RGB-D.
std::unique_ptr<sim::Simulator> simulatorIn(const std::string& scene_id, int width, int height) {
  auto scene = std::make_shared<const sim::Scene>(scenes::loadScene((trainHomes() / scene_id).string()));
  auto collision = std::make_shared<const sim::CollisionWorld>(*scene);
  sim::SimulatorConfig config;
  config.camera.width = width;
  config.camera.height = height;
  return std::make_unique<sim::Simulator>(scene, collision, config);
}

int clicksWithin(const std::vector<agents::Click>& clicks, double u, double v, double radius) {
  int n = 0;
  for (const agents::Click& c : clicks) n += std::hypot(c.u - u, c.v - v) <= radius;
  return n;
}

TEST(Demos, QuickSetIsTheSameOnOneAndTwoThreadsAndReadsBack) {
  const fs::path a = tmp("quick1"), b = tmp("quick2");
  auto r = runCli("demos generate --scenes " + trainHomes().string() + " --preset quick --threads 1 --out " + a.string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = runCli("demos generate --scenes " + trainHomes().string() + " --preset quick --threads 2 --out " + b.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<std::string> files = demoFiles(a.string());
  ASSERT_EQ(files.size(), 6u);
  for (const std::string& f : files)
    EXPECT_EQ(readFile(f), readFile(b / fs::path(f).filename())) << f;
  EXPECT_EQ(readFile(a / "manifest.json"), readFile(b / "manifest.json"));
  const Trajectory t = readTrajectory(files[0]);
  EXPECT_EQ(t.scene_id, "train_000.glb");
  EXPECT_LE(t.decisions.size(), 100u);
  ASSERT_FALSE(t.decisions.empty());
  EXPECT_FALSE(t.decisions[0].room.empty());  // labelled from the sidecar

  // demos stats: the quality figures (quick: 100 decisions per
  // trajectory cap the coverage).
  r = runCli("demos stats " + a.string() + " --json", false);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["trajectories"], 6);
  EXPECT_GT(j["frames"].get<int>(), 300);
  EXPECT_LE(j["collision_rate"].get<double>(), 0.05);
  EXPECT_GT(j["coverage_mean"].get<double>(), 0.3);
  EXPECT_GT(j["forward_fraction"].get<double>(), 0.3);
  // Every decision falls in exactly one class of the action mix.
  const auto& mix = j["decisions_by_actions"];
  EXPECT_EQ(mix["forward"].get<long long>() + mix["turn_forward"].get<long long>() + mix["turn"].get<long long>() +
                mix["none"].get<long long>(),
            j["frames"].get<long long>());
  EXPECT_GT(mix["forward"].get<long long>(), 0);
  EXPECT_GT(mix["turn_forward"].get<long long>() + mix["turn"].get<long long>(), 0);
  EXPECT_EQ(j["heatmap"], (a / "click_heatmap.png").string());
}

TEST(Demos, ShortestPathSetIsTheSameOnOneAndTwoThreadsAndEndsEachWalkWithStop) {
  const fs::path a = tmp("sp1"), b = tmp("sp2");
  const std::string args = "demos generate --kind shortest-path --scenes " + trainHomes().string() + " --preset quick";
  auto r = runCli(args + " --threads 1 --out " + a.string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = runCli(args + " --threads 2 --out " + b.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<std::string> files = demoFiles(a.string());
  ASSERT_EQ(files.size(), 12u);  // 2 per split
  std::map<std::string, int> splits;
  for (const std::string& f : files) {
    EXPECT_EQ(readFile(f), readFile(b / fs::path(f).filename())) << f;
    const Trajectory t = readTrajectory(f);
    ASSERT_EQ(t.kind, TrajectoryKind::ShortestPath) << f;
    ASSERT_TRUE(t.goal.has_value()) << f;
    ++splits[t.goal->split];
    ASSERT_FALSE(t.decisions.empty());
    EXPECT_EQ(t.decisions.back().actions[0], sim::Action::Stop) << f;
    // The walk ends on the goal pose, where the goal image is rendered.
    EXPECT_LT((t.decisions.back().pose.position - t.goal->pose.position).norm(), 0.15f) << f;
    EXPECT_GE(t.goal->length_shortest, 1.5);
  }
  EXPECT_EQ(splits.size(), 6u);
  EXPECT_EQ(readFile(a / "manifest.json"), readFile(b / "manifest.json"));
  EXPECT_EQ(nlohmann::json::parse(readFile(a / "manifest.json"))["kind"], "shortest_path");
  r = runCli("demos generate --kind teleport --scenes " + trainHomes().string() + " --out " + tmp("bad").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("teleport"), std::string::npos) << r.output;
}

TEST(Demos, ClickHeatmapIsBrightestWhereTheClicksAre) {
  const fs::path heat = tmp("heat") / "clicks.png";
  fs::create_directories(heat.parent_path());
  const auto r = runCli("demos stats " + quickSet().string() + " --json --heatmap " + heat.string(), false);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["heatmap"], heat.string());
  const cv::Mat bgr = cv::imread(heat.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  ASSERT_EQ(bgr.cols, 640);
  ASSERT_EQ(bgr.rows, 480);
  std::vector<agents::Click> clicks;
  for (const std::string& f : demoFiles(quickSet().string()))
    for (const Decision& d : readTrajectory(f).decisions) clicks.push_back(d.click);
  ASSERT_GT(clicks.size(), 300u);

  // The brightest pixel holds (nearly) as many clicks within 40 px as the
  // fullest 40 px disc anywhere (counted directly from the files, no blur).
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Point peak;
  cv::minMaxLoc(grey, nullptr, nullptr, nullptr, &peak);
  int best = 0;
  for (int v = 0; v < 480; v += 8)
    for (int u = 0; u < 640; u += 8) best = std::max(best, clicksWithin(clicks, u, v, 40));
  EXPECT_GE(clicksWithin(clicks, peak.x, peak.y, 40), 0.7 * best) << "peak at " << peak << ", best disc " << best;
  // ... and a pixel with no click within 60 px is dark.
  for (int v = 10; v < 480; v += 40)
    for (int u = 10; u < 640; u += 40)
      if (clicksWithin(clicks, u, v, 60) == 0 && std::abs(u - 256) > 2 && std::abs(u - 384) > 2 &&
          std::abs(v - 288) > 2 && v > 30) {
        EXPECT_LT(grey.at<uchar>(v, u), 40) << u << "," << v;
      }
  // The Det rule's guide lines: the turn band at u = 320 +- 64, forward line at v = 288.
  const cv::Vec3b guide(static_cast<uchar>(kHeatmapGuideColor[2]), static_cast<uchar>(kHeatmapGuideColor[1]),
                        static_cast<uchar>(kHeatmapGuideColor[0]));
  EXPECT_EQ(bgr.at<cv::Vec3b>(470, 256), guide);
  EXPECT_EQ(bgr.at<cv::Vec3b>(470, 384), guide);
  EXPECT_EQ(bgr.at<cv::Vec3b>(288, 5), guide);
}

TEST(Demos, ShowDrawsAContactSheetOfTheTrajectorysFrames) {
  const fs::path sheet = tmp("sheet") / "t1.png";
  const std::string set = quickSet().string(), scenes = trainHomes().string();
  auto r = runCli("demos show " + set + " --trajectory 1 --scenes " + scenes + " --out " + sheet.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Trajectory t = readTrajectory(demoFiles(set)[1]);
  const int d = static_cast<int>(t.decisions.size());
  // About 24 frames by default: every ceil(d / 24)-th decision.
  const int every = (d + 23) / 24, n = (d + every - 1) / every, cols = std::min(n, 6), rows = (n + cols - 1) / cols;
  const int height = std::max(rows * 262, 480);
  cv::Mat img = cv::imread(sheet.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.rows, height);
  EXPECT_EQ(img.cols, height + cols * 320);
  EXPECT_NE(r.output.find(std::to_string(n) + " frames"), std::string::npos) << r.output;

  // The second tile is decision `every` re-rendered at 320x240: compare the
  // quarter of the frame farthest from its click (no marker there).
  auto simulator = simulatorIn(t.scene_id, 320, 240);
  cv::Mat want;
  cv::cvtColor(simulator->reset(t.decisions[static_cast<size_t>(every)].pose).rgb, want, cv::COLOR_RGB2BGR);
  const agents::Click c = t.decisions[static_cast<size_t>(every)].click;
  const cv::Rect quarter(c.u < 320 ? 180 : 10, c.v < 240 ? 135 : 15, 130, 90);
  const cv::Mat tile = img(cv::Rect(height + 320, 0, 320, 240));
  EXPECT_LT(cv::norm(tile(quarter), want(quarter), cv::NORM_L1) / (quarter.area() * 3.0), 1.0);

  r = runCli("demos show " + set + " --trajectory 1 --every 50 --scenes " + scenes + " --out " + sheet.string());
  ASSERT_EQ(r.code, 0) << r.output;
  img = cv::imread(sheet.string(), cv::IMREAD_COLOR);
  const int n50 = (d + 49) / 50;
  EXPECT_EQ(img.rows, 480);
  EXPECT_EQ(img.cols, 480 + n50 * 320);
}

TEST(Demos, ShowNamesAWrongTrajectoryAMissingSceneAndAHashMismatch) {
  const std::string set = quickSet().string(), out = (tmp("sheet_bad") / "x.png").string();
  auto r = runCli("demos show " + set + " --trajectory 6 --scenes " + trainHomes().string() + " --out " + out);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--trajectory 6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("6 trajectories"), std::string::npos) << r.output;

  const fs::path other = tmp("other_homes");
  fs::create_directories(other);
  r = runCli("demos show " + set + " --trajectory 0 --scenes " + other.string() + " --out " + out);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("'train_000.glb', which is not in --scenes"), std::string::npos) << r.output;

  // Another home under the trajectory's file name.
  fs::copy_file(trainHomes() / "train_001.glb", other / "train_000.glb", fs::copy_options::overwrite_existing);
  r = runCli("demos show " + set + " --trajectory 0 --scenes " + other.string() + " --out " + out);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("hash"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(readTrajectory(demoFiles(set)[0]).scene_hash), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Demos, ExportImagesWritesLavnFoldersOfTheClickedFrames) {
  const fs::path dir = tmp("lavn");
  const auto r = runCli("demos generate --scenes " + trainHomes().string() +
                        " --preset quick --threads 2 --export-images --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<std::string> files = demoFiles(dir.string());
  ASSERT_EQ(files.size(), 6u);
  for (const auto& e : fs::directory_iterator(dir))  // no temporary folder left behind
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  for (size_t k = 0; k < files.size(); ++k) {
    SCOPED_TRACE(files[k]);
    const Trajectory t = readTrajectory(files[k]);
    const std::string env = fs::path(t.scene_id).stem().string();
    const fs::path folder = dir / ("traj_" + env + "_" + std::to_string(k));
    ASSERT_TRUE(fs::is_directory(folder));
    const size_t n = t.decisions.size();
    size_t jpgs = 0, pngs = 0;
    for (const auto& e : fs::directory_iterator(folder)) {
      jpgs += e.path().extension() == ".jpg";
      pngs += e.path().extension() == ".png";
    }
    const nlohmann::json steps = readJson(folder / "trajectory.json");
    EXPECT_EQ(steps["scene_id"], t.scene_id);
    ASSERT_EQ(steps["steps"].size(), n);
    EXPECT_EQ(jpgs, n);
    EXPECT_EQ(pngs, n);
    const nlohmann::json g = readJson(folder / "worker_graph.json");
    size_t nodes = 0;
    while (g.contains("node" + std::to_string(nodes))) ++nodes;
    EXPECT_EQ(nodes, n);
    for (const char* key : {"edges", "goal_location", "start_location", "landmarks", "actions", "env_name"})
      EXPECT_TRUE(g.contains(key)) << key;
    EXPECT_EQ(g.size(), n + 6);  // the nodes and the keys above, nothing else
    EXPECT_TRUE(g["goal_location"].is_null());
    EXPECT_TRUE(g["landmarks"].is_array());
    EXPECT_EQ(g["env_name"], env);
    EXPECT_EQ(g["actions"].size(), n);
    EXPECT_NEAR(g["start_location"][0].get<double>(), t.decisions[0].pose.position.x(), 1e-5);
    ASSERT_EQ(g["edges"].size(), n);
    int ones = 0;
    for (size_t i = 0; i < n; ++i) {
      ASSERT_EQ(g["edges"][i].size(), n);
      for (size_t j = 0; j < n; ++j) ones += g["edges"][i][j].get<int>();
      if (i + 1 < n) {
        EXPECT_EQ(g["edges"][i][i + 1], 1);
      }
    }
    EXPECT_EQ(ones, 2 * (static_cast<int>(n) - 1));
    for (size_t i = 0; i < n; ++i) {
      const auto& node = g["node" + std::to_string(i)];
      for (const char* key : {"img_path", "depth_path", "location", "orientation", "click_point", "reason"})
        ASSERT_TRUE(node.contains(key)) << "node" << i << "." << key;
      EXPECT_TRUE(fs::exists(folder / node["img_path"].get<std::string>()));
      EXPECT_EQ(node["img_path"], steps["steps"][i]["rgb"]);
      const double o = node["orientation"].get<double>();
      EXPECT_GE(o, 0.0);
      EXPECT_LT(o, 360.0);
      EXPECT_NEAR(std::remainder(o - steps["steps"][i]["yaw_deg"].get<double>(), 360.0), 0.0, 1e-3);
      EXPECT_NEAR(node["click_point"][0].get<double>(), t.decisions[i].click.u, 1e-9);
      EXPECT_EQ(steps["steps"][i]["actions"].size(), static_cast<size_t>(t.decisions[i].actions.count));
    }
  }

  // One frame against a fresh render at its pose: depth in millimetres, RGB in order.
  const Trajectory t = readTrajectory(files[1]);
  const size_t i = t.decisions.size() / 2;
  const fs::path folder = dir / ("traj_" + fs::path(t.scene_id).stem().string() + "_1");
  const nlohmann::json step = readJson(folder / "trajectory.json")["steps"][i];
  const cv::Mat depth_mm = cv::imread((folder / step["depth"].get<std::string>()).string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth_mm.type(), CV_16UC1);
  ASSERT_EQ(depth_mm.size(), cv::Size(640, 480));
  auto simulator = simulatorIn(t.scene_id, 640, 480);
  const sim::Observation& obs = simulator->reset(t.decisions[i].pose);
  int checked = 0;
  for (int v = 5; v < 480; v += 37)
    for (int u = 5; u < 640; u += 41) {
      const float m = obs.depth.at<float>(v, u);
      EXPECT_LE(std::abs(depth_mm.at<uint16_t>(v, u) - std::lround(1000.0 * m)), 1) << u << "," << v << ": " << m;
      checked += m > 0.0f;
    }
  EXPECT_GT(checked, 100);
  const cv::Mat jpg = cv::imread((folder / step["rgb"].get<std::string>()).string(), cv::IMREAD_COLOR);
  ASSERT_EQ(jpg.size(), cv::Size(640, 480));
  cv::Mat want_bgr, swapped;
  cv::cvtColor(obs.rgb, want_bgr, cv::COLOR_RGB2BGR);
  const double err = cv::norm(jpg, want_bgr, cv::NORM_L1) / (640.0 * 480 * 3);
  EXPECT_LT(err, 4.0);
  EXPECT_LT(err, cv::norm(jpg, obs.rgb, cv::NORM_L1) / (640.0 * 480 * 3));  // not stored in RGB order
  EXPECT_NEAR(step["position"][2].get<double>(), t.decisions[i].pose.position.z(), 1e-5);
  fs::remove_all(dir);  // ~70 MB of images; kept when an assertion above stops the test
}

TEST(Demos, TestHomesAreRefusedWhateverTheirName) {
  const fs::path test = tmp("testhome");
  ASSERT_EQ(runCli("scenes generate --set test --count 1 --out " + test.string()).code, 0);
  fs::rename(test / "test_00.glb", test / "train_099.glb");
  fs::remove(test / "test_00.json");
  const auto r = runCli("demos generate --scenes " + test.string() + " --preset quick --out " + tmp("refused").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("train_099.glb"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("test set"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp("refused") / "manifest.json"));
}

TEST(Demos, BadInputIsNamed) {
  EXPECT_NE(runCli("demos generate --scenes " + trainHomes().string() + " --preset huge --out " + tmp("x").string())
                .output.find("unknown demonstration preset 'huge'"),
            std::string::npos);
  const fs::path dir = tmp("broken");
  fs::create_directories(dir);
  EXPECT_NE(runCli("demos stats " + dir.string()).output.find("no manifest.json"), std::string::npos);
  std::ofstream(dir / "t.json") << "{\"scene_id\": \"a\", \"scene_hash\": \"b\", \"seed\": 1, \"coverage\": 0.5,"
                                   " \"decisions\": [{\"position\": [0, 0], \"yaw\": 0}]}";
  try {
    readTrajectory((dir / "t.json").string());
    ADD_FAILURE() << "no error";
  } catch (const navbench::Error& e) {
    EXPECT_NE(std::string(e.what()).find("decisions[0]"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "cut.json") << "{\"scene_id\": \"a\", \"scene";
  EXPECT_THROW(readTrajectory((dir / "cut.json").string()), navbench::Error);
}

}  // namespace
}  // namespace navbench::demos
