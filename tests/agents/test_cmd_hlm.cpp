// `navbench hlm clusters` and `bench hlm-match` on the quick demonstration
// set (fixture demos_quick): clusters.json holds what it promises, the
// invariants of online clustering hold per frame, the pose oracle at half
// the tolerance is pure by construction, and bad flags are named.
#include "support/RunCli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <unistd.h>

namespace navbench {
namespace {

namespace fs = std::filesystem;
using navbench::testing::runCli;

const fs::path kData = NAVBENCH_DEMOS_DATA;

std::string setArgs() {
  return "--demos " + (kData / "quick").string() + " --scenes " + (kData / "homes").string();
}

fs::path tmpDir(const std::string& name) {
  return fs::temp_directory_path() / ("navbench_hlm_" + std::to_string(::getpid())) / name;
}

TEST(KeypointClustersCli, WritesClustersJsonWithTheSweepAndPerFrameClusters) {
  const fs::path out = tmpDir("model");
  const auto r = runCli("hlm clusters " + setArgs() + " --out " + out.string() +
                        " --limit-trajectories 1 --calibrate --alphas 0.5,0.8 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(out / "clusters.json");
  ASSERT_TRUE(in) << r.output;
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("detector"), "orb");
  EXPECT_EQ(j.at("frame_size"), nlohmann::json::array({320, 240}));
  ASSERT_EQ(j.at("calibration").at("sweep").size(), 2u);
  const double alpha = j.at("alpha");
  EXPECT_TRUE(alpha == 0.5 || alpha == 0.8) << alpha;
  const double purity = j.at("purity");
  EXPECT_GE(purity, 0.0);
  EXPECT_LE(purity, 1.0);
  EXPECT_EQ(j.at("calibration").at("target_met").get<bool>(), purity >= 0.9);

  ASSERT_EQ(j.at("per_trajectory").size(), 1u);
  const nlohmann::json& t = j.at("per_trajectory")[0];
  const std::vector<int> cluster_of = t.at("cluster_of");
  const std::vector<int> centres = t.at("centres");
  const int frames = t.at("frames");
  ASSERT_EQ(cluster_of.size(), static_cast<size_t>(frames));
  EXPECT_EQ(frames, j.at("frames").get<int>());
  // Online clustering: the first frame is centre 0, a centre is in its own
  // cluster, a new cluster id is always the next one, and the counts agree.
  ASSERT_FALSE(centres.empty());
  EXPECT_EQ(centres[0], 0);
  EXPECT_EQ(cluster_of[0], 0);
  for (size_t id = 0; id < centres.size(); ++id) EXPECT_EQ(cluster_of[static_cast<size_t>(centres[id])], static_cast<int>(id));
  int next = 0;
  for (int id : cluster_of) {
    ASSERT_LE(id, next);
    if (id == next) ++next;
  }
  EXPECT_EQ(next, static_cast<int>(centres.size()));
  EXPECT_EQ(t.at("clusters").get<int>(), next);
  EXPECT_EQ(j.at("clusters").get<int>(), next);
  EXPECT_NEAR(j.at("clusters_per_315_frames").get<double>(), 315.0 * next / frames, 1e-9);

  // Frames within half the tolerance of one centre are within it of each other.
  const nlohmann::json& oracle = j.at("pose_oracle");
  ASSERT_EQ(oracle.size(), 2u);
  EXPECT_EQ(oracle[0].at("radius_meters").get<double>(), 0.75);
  EXPECT_EQ(oracle[0].at("purity").get<double>(), 1.0);
  EXPECT_GE(oracle[0].at("clusters").get<int>(), oracle[1].at("clusters").get<int>());
  fs::remove_all(tmpDir(""));
}

TEST(KeypointClustersCli, BadFlagsAreNamed) {
  const std::string out = " --out " + tmpDir("bad").string();
  auto r = runCli("hlm clusters " + setArgs() + out + " --alpha 0.5 --calibrate");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--alpha"), std::string::npos) << r.output;
  r = runCli("hlm clusters " + setArgs() + out + " --detector surf");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("surf"), std::string::npos) << r.output;
  r = runCli("hlm clusters " + setArgs() + out + " --calibrate --alphas 0.5,1.5");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("1.5"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmpDir("bad") / "clusters.json"));
}

TEST(KeypointClustersCli, BenchReportsBothDetectors) {
  const auto r = runCli("bench hlm-match " + setArgs() + " --frames 12 --pairs 6 --repeats 1 --json", false);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  for (const char* d : {"sift", "orb"}) {
    EXPECT_GT(j.at(d).at("keypoints_mean").get<double>(), 50.0) << d;
    EXPECT_GT(j.at(d).at("match_ms").get<double>(), 0.0) << d;
    EXPECT_EQ(j.at(d).at("adjacent").at("pairs").get<int>(), 6) << d;
    // Neighbouring decisions see much the same view.
    EXPECT_GT(j.at(d).at("adjacent").at("confidence_mean").get<double>(), 0.3) << d;
  }
}

}  // namespace
}  // namespace navbench
