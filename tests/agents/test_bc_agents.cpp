// The shipped BC baselines (models/bc_gru-cpu, models/bc_metric_map-cpu)
// through the CLI on the quick test episodes: they load from a fresh
// checkout with no options, the first episode of every split reproduces the
// records committed beside the weights exactly, alone and in lockstep
// batches on two workers, bc_metric_map's run says it used pose (and
// `navbench table` marks its row) while bc_gru's does not, and a model that
// lost its encoder is a clear error.
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace navbench {
namespace {

namespace fs = std::filesystem;

const std::string kData = NAVBENCH_EVAL_DATA;
const std::string kModels = std::string(NAVBENCH_SOURCE_DIR) + "/models";

fs::path runAgent(const std::string& agent, const std::string& name, const std::string& extra) {
  const fs::path out = fs::path(::testing::TempDir()) / (agent + "_" + name);
  fs::remove_all(out);
  const testing::CliResult r =
      testing::runCli("eval --agent " + agent + " --episodes " + kData + "/episodes/quick-s0-n3 --scenes " + kData +
                      "/scenes --limit 1 --out " + out.string() + " --progress quiet " + extra);
  EXPECT_EQ(r.code, 0) << r.output;
  return out;
}

class BcShipped : public ::testing::TestWithParam<std::string> {};

TEST_P(BcShipped, ReproducesItsCommittedRecordsAloneAndInBatchesAndSaysWhetherItUsedPose) {
  const std::string agent = GetParam();
  const auto expected = testing::episodeRecords(kModels + "/" + agent + "-cpu/quick_records.jsonl");
  ASSERT_EQ(expected.size(), 6u);
  for (const std::string& name : {std::string("one"), std::string("batched")}) {
    const fs::path run = runAgent(agent, name, name == "one" ? "--threads 1" : "--threads 2 --batch 3");
    const auto got = testing::episodeRecords(run / "episodes.jsonl");
    ASSERT_EQ(got.size(), expected.size()) << name;
    for (const auto& [key, record] : expected) {
      ASSERT_TRUE(got.count(key)) << key;
      EXPECT_EQ(got.at(key), record) << key << " " << name;
    }
    if (name == "batched") continue;
    std::ifstream in(run / "config.yaml");
    const std::string config((std::istreambuf_iterator<char>(in)), {});
    const testing::CliResult t = testing::runCli("table " + run.string(), false);
    ASSERT_EQ(t.code, 0) << t.output;
    if (agent == "bc_metric_map") {
      EXPECT_NE(config.find("uses_pose: true"), std::string::npos) << config;
      EXPECT_NE(t.output.find("bc_metric_map \u2020"), std::string::npos) << t.output;
    } else {
      EXPECT_EQ(config.find("uses_pose"), std::string::npos) << config;
      EXPECT_EQ(t.output.find("\u2020"), std::string::npos) << t.output;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Agents, BcShipped, ::testing::Values("bc_gru", "bc_metric_map"));

TEST(BcShippedPose, AModelWithoutItsEncoderIsAClearError) {
  const fs::path dir = fs::path(::testing::TempDir()) / "bc_lost";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kModels + "/bc_gru-cpu/model.json", dir / "model.json");
  fs::copy_file(kModels + "/bc_gru-cpu/net.pt", dir / "net.pt");
  const fs::path cfg = dir / "options.yaml";
  std::ofstream(cfg) << "model: " << (dir / "model.json").string() << "\n";
  const fs::path out = dir / "run";
  const testing::CliResult r = testing::runCli("eval --agent bc_gru --agent-config " + cfg.string() + " --episodes " +
                                               kData + "/episodes/quick-s0-n3 --scenes " + kData +
                                               "/scenes --limit 1 --out " + out.string() + " --progress quiet");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("encoder"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace navbench
