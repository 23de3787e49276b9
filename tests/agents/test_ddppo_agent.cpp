// The shipped DD-PPO policy (models/ddppo-cpu) through the CLI on the quick
// test episodes: it loads from a fresh checkout with no options, and the
// first episode of every split reproduces the records committed beside the
// weights exactly, alone and in lockstep batches on two workers (its actions
// are sampled from a generator seeded by the episode). Its manifest names
// the steps it was trained for, and a tampered policy is refused.
#include "support/CommittedRecords.h"
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace navbench {
namespace {

namespace fs = std::filesystem;

const std::string kData = NAVBENCH_EVAL_DATA;
const std::string kModels = std::string(NAVBENCH_SOURCE_DIR) + "/models";

TEST(DdppoShipped, ReproducesItsCommittedRecordsAloneAndInBatches) {
  std::vector<fs::path> runs;
  testing::expectCommittedRecords("ddppo", kModels + "/ddppo-cpu/quick_records.jsonl", kData, "ddppo", runs);
  EXPECT_EQ(runs.size(), 2u);
}

TEST(DdppoShipped, RefusesATamperedPolicy) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ddppo_tampered";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kModels + "/ddppo-cpu/model.json", dir / "model.json");
  fs::copy_file(kModels + "/ddppo-cpu/policy.pt", dir / "policy.pt");
  std::fstream f(dir / "policy.pt", std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(200);
  f.put('\x7f');
  f.close();
  const fs::path cfg = dir / "agent.yaml";
  std::ofstream(cfg) << "model: " << (dir / "model.json").string() << "\n";
  const testing::CliResult r = testing::runCli("eval --agent ddppo --agent-config " + cfg.string() + " --episodes " +
                                                   kData + "/episodes/quick-s0-n3 --scenes " + kData +
                                                   "/scenes --limit 1 --progress quiet --out " + (dir / "run").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("hash"), std::string::npos) << r.output;
}

}  // namespace
TEST(DdppoShipped, ARunIsNotResumedWithOtherWeights) {
  // The shipped model moves on as its run is shipped again: a run begun with
  // one policy must not be finished by another.
  const fs::path dir = fs::path(::testing::TempDir()) / "ddppo_reshipped";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kModels + "/ddppo-cpu/model.json", dir / "model.json");
  fs::copy_file(kModels + "/ddppo-cpu/policy.pt", dir / "policy.pt");
  const fs::path cfg = dir / "agent.yaml";
  std::ofstream(cfg) << "model: " << (dir / "model.json").string() << "\n";
  const std::string eval = "eval --agent ddppo --agent-config " + cfg.string() + " --episodes " + kData +
                           "/episodes/quick-s0-n3 --scenes " + kData + "/scenes --limit 1 --progress quiet --out " +
                           (dir / "run").string();
  ASSERT_EQ(testing::runCli(eval).code, 0);
  const testing::CliResult same = testing::runCli(eval + " --resume");
  EXPECT_EQ(same.code, 0) << same.output;
  std::ofstream(dir / "model.json", std::ios::app) << "\n";  // another manifest (a re-shipped model)
  const testing::CliResult other = testing::runCli(eval + " --resume");
  EXPECT_NE(other.code, 0);
  EXPECT_NE(other.output.find("has changed since the run began"), std::string::npos) << other.output;
  EXPECT_NE(other.output.find("model.json"), std::string::npos) << other.output;
}

}  // namespace navbench
