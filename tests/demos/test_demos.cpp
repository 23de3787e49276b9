// Demonstration sets through the CLI: deterministic for any thread count,
// files that read back, clear errors for test homes and broken files, and the
// quality figures of `demos stats`.
#include "core/Error.h"
#include "demos/DemoGenerator.h"
#include "demos/Trajectory.h"
#include "support/RunCli.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace navbench::demos {
namespace {

namespace fs = std::filesystem;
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
