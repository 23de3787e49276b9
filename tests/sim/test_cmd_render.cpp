// `navbench render` and `navbench bench sim`, run as a user would.
#include "support/RunCli.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using Result = navbench::testing::CliResult;
Result run(const std::string& args) { return navbench::testing::runCli(args); }

const std::string kRoom = std::string(NAVBENCH_TEST_DATA) + "/external/simple_room.glb";

fs::path outDir() {
  const fs::path d = fs::temp_directory_path() / ("navbench_cmd_render_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(CmdRender, WritesRgbAndDepthPngs) {
  const fs::path rgb = outDir() / "view.png", depth = outDir() / "depth.png";
  const Result r = run("render --scene " + kRoom + " --up z --position 0,0,0 --yaw 30 --width 160 --height 120 --out " +
                       rgb.string() + " --depth-out " + depth.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const cv::Mat img = cv::imread(rgb.string());
  ASSERT_EQ(img.cols, 160);
  ASSERT_EQ(img.rows, 120);
  cv::Scalar mean, stddev;
  cv::meanStdDev(img, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 5.0) << "rendered view is uniform";
  EXPECT_EQ(cv::imread(depth.string()).cols, 160);
}

TEST(CmdRender, BadInputExitsNonZeroNamingTheProblem) {
  const std::string out = (outDir() / "bad.png").string();
  Result r = run("render --scene " + kRoom + " --up z --position 0,nan,0 --yaw 0 --out " + out);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("position"), std::string::npos) << r.output;
  r = run("render --scene /nonexistent/home.glb --position 0,0,0 --yaw 0 --out " + out);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("/nonexistent/home.glb"), std::string::npos) << r.output;
  r = run("render --scene " + kRoom + " --position 0,0 --yaw 0 --out " + out);
  EXPECT_NE(r.code, 0);
  r = run("render --scene " + kRoom + " --position 0,0,0 --yaw 0 --out " + out + " --no-such-flag");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("no-such-flag"), std::string::npos) << r.output;
}

TEST(CmdBenchSim, PrintsTheFiguresAsJson) {
  const Result r = run("bench sim --scene " + kRoom + " --up z --width 32 --height 24 --steps 40 --threads 2 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* key : {"\"steps_per_second\"", "\"render_ms\"", "\"collision_us\"", "\"triangles\":84",
                          "\"peak_rss_mb\"", "\"threads\":2"}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " missing in " << r.output;
  }
}

TEST(CmdBenchSim, StepsBatchesWithASharedOrOwnRenderers) {
  for (const char* own : {"", " --own-renderers"}) {
    const Result r = run("bench sim --scene " + kRoom + " --up z --width 32 --height 24 --steps 40 --threads 2 " +
                         "--per-thread 3 --json" + own);
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* key : {"\"steps\":80", "\"per_thread\":3", "\"triangles\":84"})
      EXPECT_NE(r.output.find(key), std::string::npos) << key << " missing in " << r.output;
    EXPECT_NE(r.output.find(*own ? "\"own_renderers\":true" : "\"own_renderers\":false"), std::string::npos) << r.output;
  }
  const Result bad = run("bench sim --scene " + kRoom + " --per-thread 0");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.output.find("--per-thread 0 must be in 1..64"), std::string::npos) << bad.output;
}
