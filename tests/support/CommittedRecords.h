#pragma once
// The shipped-model records tests: `eval --agent AGENT` on the first quick
// episode of every split, alone (one thread) and in lockstep batches (two
// workers of three), must give the records committed beside the weights.
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace navbench::testing {

/// Runs both evaluations of `agent` on the eval fixture `data` into
/// TempDir()/<prefix>_one and _batched, expects `records` (6 of them) from
/// each, and leaves the two run directories in `runs` for further checks.
/// `options` are further eval options (an --agent-config, a --sim-config).
inline void expectCommittedRecords(const std::string& agent, const std::string& records, const std::string& data,
                                   const std::string& prefix, std::vector<std::filesystem::path>& runs,
                                   const std::string& options = "") {
  const auto expected = episodeRecords(records);
  ASSERT_EQ(expected.size(), 6u);
  for (const std::string& name : {std::string("one"), std::string("batched")}) {
    const std::filesystem::path out = std::filesystem::path(::testing::TempDir()) / (prefix + "_" + name);
    std::filesystem::remove_all(out);
    const CliResult r = runCli("eval --agent " + agent + " --episodes " + data + "/episodes/quick-s0-n3 --scenes " +
                               data + "/scenes --limit 1 --out " + out.string() + " --progress quiet " + options + " " +
                               (name == "one" ? "--threads 1" : "--threads 2 --batch 3"));
    ASSERT_EQ(r.code, 0) << r.output;
    const auto got = episodeRecords(out / "episodes.jsonl");
    ASSERT_EQ(got.size(), expected.size()) << name;
    for (const auto& [key, record] : expected) {
      ASSERT_TRUE(got.count(key)) << key;
      EXPECT_EQ(got.at(key), record) << key << " " << name;
    }
    runs.push_back(out);
  }
}

}  // namespace navbench::testing
