// The shipped NRNS model (models/nrns-cpu) through the CLI on the quick test
// episodes: it loads from a fresh checkout with no options, the first
// episode of every split reproduces the records committed beside the
// weights exactly, alone and in lockstep batches on two workers, and its run
// says it used pose (`navbench table` marks its row with a dagger).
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
  const auto expected = testing::episodeRecords(kModels + "/nrns-cpu/quick_records.jsonl");
  ASSERT_EQ(expected.size(), 6u);
  for (const std::string& name : {std::string("one"), std::string("batched")}) {
    const fs::path out = fs::path(::testing::TempDir()) / ("nrns_" + name);
    fs::remove_all(out);
    const testing::CliResult r = testing::runCli(
        "eval --agent nrns --episodes " + kData + "/episodes/quick-s0-n3 --scenes " + kData + "/scenes --limit 1 --out " +
        out.string() + " --progress quiet " + (name == "one" ? "--threads 1" : "--threads 2 --batch 3"));
    ASSERT_EQ(r.code, 0) << r.output;
    const auto got = testing::episodeRecords(out / "episodes.jsonl");
    ASSERT_EQ(got.size(), expected.size()) << name;
    for (const auto& [key, record] : expected) {
      ASSERT_TRUE(got.count(key)) << key;
      EXPECT_EQ(got.at(key), record) << key << " " << name;
    }
    EXPECT_NE(testing::fileBytes(out / "config.yaml").find("uses_pose: true"), std::string::npos);
    const testing::CliResult t = testing::runCli("table " + out.string(), false);
    ASSERT_EQ(t.code, 0) << t.output;
    EXPECT_NE(t.output.find("nrns \u2020"), std::string::npos) << t.output;
  }
}

}  // namespace
}  // namespace navbench
