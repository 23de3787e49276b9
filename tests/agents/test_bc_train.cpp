// `navbench train bc_gru|bc_metric_map` on the quick shortest-path set
// (fixture demos_quick): each network overfits its handful of episodes
// (step accuracy against the follower's actions), resume redoes nothing,
// and the wrong kind of set or a missing encoder is a clear error.
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace navbench {
namespace {

namespace fs = std::filesystem;
using navbench::testing::fileBytes;
using navbench::testing::readJson;
using navbench::testing::runCli;

const fs::path kData = NAVBENCH_DEMOS_DATA;
const std::string kEncoder = std::string(NAVBENCH_SOURCE_DIR) + "/models/feudalnav-cpu/hlm";

fs::path tmpDir(const std::string& name) {
  return fs::temp_directory_path() / ("navbench_train_bc_" + std::to_string(::getpid())) / name;
}

std::string trainArgs(const std::string& agent, const fs::path& out, const std::string& set = "shortest") {
  return "train " + agent + " --demos " + (kData / set).string() + " --scenes " + (kData / "homes").string() +
         " --encoder " + kEncoder + " --preset quick --threads 2 --out " + out.string();
}

TEST(BcTraining, GruOverfitsAHandfulOfEpisodesAndResumesWithoutRetraining) {
  const fs::path out = tmpDir("gru");
  fs::remove_all(out);
  const auto r = runCli(trainArgs("bc_gru", out));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json m = readJson(out / "model.json");
  EXPECT_EQ(m.at("kind"), "bc_gru");
  EXPECT_GE(m.at("train_accuracy").get<double>(), 0.9) << r.output;
  EXPECT_GT(m.at("config").at("inflection_coefficient").get<double>(), 1.0);
  EXPECT_TRUE(m.at("encoder").at("frozen").get<bool>());
  EXPECT_EQ(m.at("resumed_from_epoch").get<int>(), 0);
  const std::string weights = fileBytes(out / "net.pt");
  const auto again = runCli(trainArgs("bc_gru", out) + " --resume");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(fileBytes(out / "net.pt"), weights);
  const nlohmann::json resumed = readJson(out / "model.json");
  EXPECT_TRUE(resumed.at("resumed").get<bool>());
  // Every epoch was done: the resume started after the last one.
  EXPECT_EQ(resumed.at("resumed_from_epoch").get<size_t>(), m.at("history").size());
  // Without --resume a finished model is not overwritten.
  const auto clash = runCli(trainArgs("bc_gru", out));
  EXPECT_NE(clash.code, 0);
  EXPECT_NE(clash.output.find("--resume"), std::string::npos) << clash.output;
}

TEST(BcTraining, MetricMapNetOverfitsAHandfulOfEpisodes) {
  const fs::path out = tmpDir("map");
  fs::remove_all(out);
  const auto r = runCli(trainArgs("bc_metric_map", out));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json m = readJson(out / "model.json");
  EXPECT_EQ(m.at("kind"), "bc_metric_map");
  EXPECT_EQ(m.at("config").at("map").at("size"), 240);
  EXPECT_GE(m.at("train_accuracy").get<double>(), 0.85) << r.output;
}

TEST(BcTraining, AnExplorationSetOrAMissingEncoderIsAClearError) {
  const auto wrong = runCli(trainArgs("bc_gru", tmpDir("wrong"), "quick"));
  EXPECT_NE(wrong.code, 0);
  EXPECT_NE(wrong.output.find("shortest-path set"), std::string::npos) << wrong.output;
  const auto no_encoder = runCli("train bc_gru --demos " + (kData / "shortest").string() + " --scenes " +
                                 (kData / "homes").string() + " --encoder /nonexistent/hlm --out " +
                                 tmpDir("noenc").string());
  EXPECT_NE(no_encoder.code, 0);
  EXPECT_NE(no_encoder.output.find("/nonexistent/hlm"), std::string::npos) << no_encoder.output;
}

}  // namespace
}  // namespace navbench
