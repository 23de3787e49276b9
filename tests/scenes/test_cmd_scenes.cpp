// The `navbench scenes` commands, run as a user would.
#include "support/RunCli.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace {
using Result = navbench::testing::CliResult;
Result run(const std::string& args) { return navbench::testing::runCli(args); }
fs::path freshDir() {
  fs::path d = fs::temp_directory_path() / ("navbench_cmd_scenes_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}
}  // namespace

TEST(CmdScenes, GenerateThenTopDown) {
  const fs::path dir = freshDir();
  Result r = run("scenes generate --set test --count 1 --out " + dir.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("[1/1] test_00"), std::string::npos) << r.output;  // progress on stderr
  EXPECT_NE(r.output.find("\"generated\": 1"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::is_regular_file(dir / "test_00.glb"));
  ASSERT_TRUE(fs::is_regular_file(dir / "test_00.json"));
  r = run("scenes generate --set test --count 1 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("up to date"), std::string::npos) << r.output;

  r = run("scenes topdown --scene " + (dir / "test_00.glb").string() + " --out " + (dir / "map.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const cv::Mat map = cv::imread((dir / "map.png").string());
  ASSERT_FALSE(map.empty());
  EXPECT_GT(map.cols, 200);
  EXPECT_GT(map.rows, 200);
  EXPECT_NE(r.output.find("island"), std::string::npos) << r.output;

  // The navigable area is tinted green (largest island); without the overlay
  // far fewer pixels are that green.
  r = run("scenes topdown --no-navigable --scene " + (dir / "test_00.glb").string() + " --out " +
          (dir / "plain.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const cv::Mat plain = cv::imread((dir / "plain.png").string());
  ASSERT_EQ(plain.size(), map.size());
  auto greenShare = [](const cv::Mat& bgr) {
    int n = 0;
    for (int y = 0; y < bgr.rows; ++y) {
      for (int x = 0; x < bgr.cols; ++x) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);  // B, G, R
        n += (p[1] > p[2] + 30 && p[1] > p[0] + 30) ? 1 : 0;
      }
    }
    return static_cast<double>(n) / static_cast<double>(bgr.total());
  };
  EXPECT_GT(greenShare(map), greenShare(plain) + 0.15);
  fs::remove_all(dir);
}

TEST(CmdScenes, BadInputFailsWithAClearMessage) {
  const fs::path dir = freshDir();
  Result r = run("scenes generate --set val --out " + dir.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("unknown scene set 'val'"), std::string::npos) << r.output;
  r = run("scenes generate --set test --count 0 --out " + dir.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("count 0"), std::string::npos) << r.output;
  r = run("scenes generate --set test --count 99 --out " + dir.string());
  EXPECT_NE(r.code, 0);
  r = run("scenes generate --set test --count abc --out " + dir.string());
  EXPECT_NE(r.code, 0);
  r = run("scenes generate --set test --count 1 --out /proc/navbench_nope");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("/proc/navbench_nope"), std::string::npos) << r.output;
  r = run("scenes topdown --scene /nonexistent/scene.glb --out " + (dir / "m.png").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("/nonexistent/scene.glb"), std::string::npos) << r.output;
  r = run("scenes topdown --scene /nonexistent/scene.glb --up w --out m.png");
  EXPECT_NE(r.code, 0);
  fs::remove_all(dir);
}
