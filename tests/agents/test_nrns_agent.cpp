// The shipped NRNS model (models/nrns-cpu) through the CLI on the quick test
// episodes: it loads from a fresh checkout with no options, the first
// episode of every split reproduces the records committed beside the
// weights exactly, alone and in lockstep batches on two workers, and its run
// says it used pose (`navbench table` marks its row with a dagger). The
// same for the w/ noise model (models/nrns_noise-cpu) under
// configs/sim/nrns-noise.yaml, the noise it was trained for.
#include "support/CommittedRecords.h"
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace navbench {
namespace {

namespace fs = std::filesystem;

const std::string kData = NAVBENCH_EVAL_DATA;
const std::string kModels = std::string(NAVBENCH_SOURCE_DIR) + "/models";

TEST(NrnsShipped, ReproducesItsCommittedRecordsAloneAndInBatchesAndSaysItUsedPose) {
  std::vector<fs::path> runs;
  testing::expectCommittedRecords("nrns", kModels + "/nrns-cpu/quick_records.jsonl", kData, "nrns", runs);
  ASSERT_EQ(runs.size(), 2u);
  for (const fs::path& out : runs) {
    EXPECT_NE(testing::fileBytes(out / "config.yaml").find("uses_pose: true"), std::string::npos);
    const testing::CliResult t = testing::runCli("table " + out.string(), false);
    ASSERT_EQ(t.code, 0) << t.output;
    EXPECT_NE(t.output.find("nrns \u2020"), std::string::npos) << t.output;
  }
}

TEST(NrnsNoiseShipped, ReproducesItsCommittedRecordsUnderItsNoise) {
  const fs::path options = fs::path(::testing::TempDir()) / "nrns_noise_options.yaml";
  std::ofstream(options) << "model: " << kModels << "/nrns_noise-cpu/model.json\n";
  std::vector<fs::path> runs;
  testing::expectCommittedRecords("nrns", kModels + "/nrns_noise-cpu/quick_records.jsonl", kData, "nrns_noise", runs,
                                  "--agent-config " + options.string() + " --sim-config " + NAVBENCH_SOURCE_DIR +
                                      "/configs/sim/nrns-noise.yaml");
  ASSERT_EQ(runs.size(), 2u);
  for (const fs::path& out : runs) {
    const std::string config = testing::fileBytes(out / "config.yaml");
    EXPECT_NE(config.find("nrns_noise-cpu/model.json"), std::string::npos) << config;
    const testing::CliResult t = testing::runCli("table " + out.string(), false);
    ASSERT_EQ(t.code, 0) << t.output;
    EXPECT_NE(t.output.find("nrns (actuation noise, pose noise) \u2020"), std::string::npos) << t.output;
  }
}

}  // namespace
}  // namespace navbench
