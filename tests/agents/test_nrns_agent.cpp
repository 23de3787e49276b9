// The shipped NRNS model (models/nrns-cpu) through the CLI on the quick test
// episodes: it loads from a fresh checkout with no options, the first
// episode of every split reproduces the records committed beside the
// weights exactly, alone and in lockstep batches on two workers, and its run
// says it used pose (`navbench table` marks its row with a dagger).
#include "support/CommittedRecords.h"
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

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

}  // namespace
}  // namespace navbench
