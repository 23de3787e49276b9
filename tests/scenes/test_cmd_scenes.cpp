// The `navbench scenes` commands, run as a user would.
#include "tests/support/RunCli.h"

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
