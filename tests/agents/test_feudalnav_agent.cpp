// The shipped FeudalNav (models/feudalnav-cpu) through the CLI on the quick
// test episodes: it loads from a fresh checkout, and the first two episodes
// of every split (12) reproduce the records committed beside the weights
// exactly; two workers in lockstep batches of 4 give the same records as one
// worker alone (each worker keeps one torch thread).
#include "support/CommittedRecords.h"
#include "support/RunCli.h"
#include "support/TestFiles.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace navbench {
namespace {

namespace fs = std::filesystem;

const std::string kData = NAVBENCH_EVAL_DATA;
const std::string kModel = std::string(NAVBENCH_SOURCE_DIR) + "/models/feudalnav-cpu";

fs::path runFeudalNav(const std::string& name, const std::string& extra) {
  const fs::path out = fs::path(::testing::TempDir()) / ("feudalnav_" + name);
  fs::remove_all(out);
  const testing::CliResult r = testing::runCli("eval --agent feudalnav --episodes " + kData +
                                               "/episodes/quick-s0-n3 --scenes " + kData + "/scenes --limit 2 --out " +
                                               out.string() + " --progress quiet " + extra);
  EXPECT_EQ(r.code, 0) << r.output;
  return out / "episodes.jsonl";
}

TEST(FeudalNavShipped, ReproducesItsCommittedRecords) {
  const auto expected = testing::episodeRecords(kModel + "/quick_records.jsonl");
  ASSERT_EQ(expected.size(), 12u);
  const auto got = testing::episodeRecords(runFeudalNav("one", "--threads 1"));
  ASSERT_EQ(got.size(), expected.size());
  for (const auto& [key, record] : expected) {
    ASSERT_TRUE(got.count(key)) << key;
    EXPECT_EQ(got.at(key), record) << key;
  }
  int stopped = 0;
  for (const auto& [key, record] : got) stopped += record.at("stop_called").get<bool>() ? 1 : 0;
  EXPECT_GT(stopped, 0) << "the goal stop rule never fired";
}

TEST(FeudalNavShipped, TwoWorkersInBatchesGiveTheSameRecords) {
  const auto one = testing::episodeRecords(kModel + "/quick_records.jsonl");
  const auto batched = testing::episodeRecords(runFeudalNav("batched", "--threads 2 --batch 4"));
  ASSERT_EQ(batched.size(), one.size());
  int differ = 0;
  for (const auto& [key, record] : one) differ += batched.count(key) && batched.at(key) == record ? 0 : 1;
  // At most 1% may differ where float batching flips a decision: of 12, none.
  EXPECT_EQ(differ, 0);
}

// The component oracles: privileged runs, marked in the table. With the
// oracle stop every episode that came within the success radius succeeds
// (it stops there), and one that never did is not a success; the waypoint
// oracle walks the geodesic's clicks and with both every episode succeeds
// on these short quick episodes.
TEST(FeudalNavOracles, TheOracleStopSucceedsExactlyWhereTheAgentCameWithinTheRadius) {
  for (const std::string agent : {"feudalnav+oracle_stop", "feudalnav+oracle_stop+oracle_waypoint"}) {
    const fs::path out = fs::path(::testing::TempDir()) / ("feudalnav_" + agent);
    fs::remove_all(out);
    const testing::CliResult r = testing::runCli("eval --agent " + agent + " --episodes " + kData +
                                                 "/episodes/quick-s0-n3 --scenes " + kData +
                                                 "/scenes --limit 1 --threads 2 --out " + out.string() +
                                                 " --progress quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(testing::fileBytes(out / "config.yaml").find("privileged: true"), std::string::npos);
    EXPECT_NE(testing::fileBytes(out / "table.md").find(agent + " \u2021"), std::string::npos);
    int within = 0;
    for (const auto& [key, rec] : testing::episodeRecords(out / "episodes.jsonl")) {
      const bool came = !rec.at("first_step_within_success").is_null();
      within += came ? 1 : 0;
      EXPECT_EQ(rec.at("success").get<bool>(), came) << agent << " " << key;
      if (came) {
        EXPECT_EQ(rec.at("steps").get<int>(), rec.at("first_step_within_success").get<int>() + 1) << key;
      }
    }
    EXPECT_GT(within, 0) << agent;
  }
}

// `agent`'s records on the quick episodes (2 per split, batches of 4), run
// into TempDir/`dir`; its run directory must say it read nothing privileged.
std::map<std::string, nlohmann::json> unprivilegedVariantRecords(const std::string& agent, const std::string& dir) {
  const fs::path out = fs::path(::testing::TempDir()) / dir;
  fs::remove_all(out);
  const testing::CliResult r = testing::runCli("eval --agent " + agent + " --episodes " + kData +
                                               "/episodes/quick-s0-n3 --scenes " + kData + "/scenes --limit 2 --out " +
                                               out.string() + " --progress quiet --threads 2 --batch 4");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(testing::fileBytes(out / "config.yaml").find("privileged: false"), std::string::npos);
  return testing::episodeRecords(out / "episodes.jsonl");
}

// feudalnav+confirm walks exactly as FeudalNav until the stop rule first
// passes; there it steers toward the match and checks again instead of
// stopping, so wherever FeudalNav stopped, the confirmed agent is still
// walking at that step. It reads nothing privileged.
TEST(FeudalNavConfirm, NeverStopsWhereTheRuleFirstPasses) {
  const auto plain = testing::episodeRecords(kModel + "/quick_records.jsonl");
  const auto confirmed = unprivilegedVariantRecords("feudalnav+confirm", "feudalnav_confirm");
  ASSERT_EQ(confirmed.size(), plain.size());
  int stopped = 0;
  for (const auto& [key, rec] : plain) {
    if (!rec.at("stop_called").get<bool>()) continue;
    ++stopped;
    ASSERT_TRUE(confirmed.count(key)) << key;
    EXPECT_GT(confirmed.at(key).at("steps").get<int>(), rec.at("steps").get<int>()) << key;
  }
  EXPECT_GT(stopped, 0);
}

// feudalnav+nostop walks exactly as FeudalNav until FeudalNav's first stop
// and never stops: the rollouts the goal thresholds are calibrated on per
// episode. Where FeudalNav came within the success distance, nostop came
// there at the same step; where FeudalNav stopped, nostop walks on.
TEST(FeudalNavNoStop, WalksAsFeudalNavAndNeverStops) {
  const auto plain = testing::episodeRecords(kModel + "/quick_records.jsonl");
  const auto rollouts = unprivilegedVariantRecords("feudalnav+nostop", "feudalnav_nostop");
  ASSERT_EQ(rollouts.size(), plain.size());
  int stopped = 0, came = 0;
  for (const auto& [key, rec] : plain) {
    ASSERT_TRUE(rollouts.count(key)) << key;
    const auto& n = rollouts.at(key);
    EXPECT_FALSE(n.at("stop_called").get<bool>()) << key;
    EXPECT_GE(n.at("steps").get<int>(), rec.at("steps").get<int>()) << key;
    if (rec.at("stop_called").get<bool>()) {
      ++stopped;
      EXPECT_GT(n.at("steps").get<int>(), rec.at("steps").get<int>()) << key;
    }
    if (!rec.at("first_step_within_success").is_null()) {
      ++came;
      EXPECT_EQ(n.at("first_step_within_success"), rec.at("first_step_within_success")) << key;
    }
  }
  EXPECT_GT(stopped, 0);
  EXPECT_GT(came, 0);
}

TEST(FeudalNavShipped, AMissingWayNetIsAClearError) {
  const fs::path cfg = fs::path(::testing::TempDir()) / "feudalnav_c.yaml";
  std::ofstream(cfg) << "mpm: C\nwaynet: rgbd-m\nworker: det\n";
  const fs::path out = fs::path(::testing::TempDir()) / "feudalnav_missing";
  fs::remove_all(out);
  const testing::CliResult r = testing::runCli("eval --agent feudalnav --agent-config " + cfg.string() +
                                               " --episodes " + kData + "/episodes/quick-s0-n3 --scenes " + kData +
                                               "/scenes --limit 1 --out " + out.string() + " --progress quiet");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("waynet-C-rgbd-m"), std::string::npos) << r.output;
}

// Table 2's model (models/feudalnav_table2-cpu, scripts/table2-model.sh):
// its own WayNets beside the shipped model's HLM and worker, which its
// manifest names in ../feudalnav-cpu. Its row C, 3 RGBD-M, Det reproduces
// the records committed beside it, alone and in batches.
TEST(FeudalNavTable2Model, ItsRowReproducesItsCommittedRecords) {
  const std::string model = std::string(NAVBENCH_SOURCE_DIR) + "/models/feudalnav_table2-cpu";
  const fs::path cfg = fs::path(::testing::TempDir()) / "feudalnav_table2.yaml";
  std::ofstream(cfg) << "model: " << model << "/model.json\nmpm: C\nwaynet: 3rgbd-m\nworker: det\n";
  std::vector<fs::path> runs;
  testing::expectCommittedRecords("feudalnav", model + "/quick_records.jsonl", kData, "feudalnav_table2", runs,
                                  "--agent-config " + cfg.string());
  ASSERT_EQ(runs.size(), 2u);
  const testing::CliResult t = testing::runCli("table --table 2 " + runs[0].string(), false);
  ASSERT_EQ(t.code, 0) << t.output;
  EXPECT_NE(t.output.find("| C | 3 RGBD-M | Det |"), std::string::npos) << t.output;
}

}  // namespace
}  // namespace navbench

namespace navbench {
namespace {

// The torch plugin's commands reach the CLI through its registration (no
// list in apps/): `train` lists every learned agent's, `bench --help` the
// plugins' benchmarks, and an unknown one is an error that lists them.
TEST(PluginCommands, TrainListsThePluginsCommandsAndRefusesAnUnknownOne) {
  const testing::CliResult help = testing::runCli("train --help");
  EXPECT_EQ(help.code, 0) << help.output;
  for (const char* name : {"hlm", "feudalnav", "clicknet", "bc_gru", "bc_metric_map"})
    EXPECT_NE(help.output.find(std::string("  ") + name + " "), std::string::npos) << name << "\n" << help.output;
  const testing::CliResult unknown = testing::runCli("train no_such_agent --demos x");
  EXPECT_NE(unknown.code, 0);
  EXPECT_NE(unknown.output.find("unknown command 'navbench train no_such_agent'"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("feudalnav"), std::string::npos) << unknown.output;
  const testing::CliResult viz = testing::runCli("viz --help");
  EXPECT_NE(viz.output.find("  mpm "), std::string::npos) << viz.output;
  // `bench --help` lists the plugins' bench commands after the CLI's own.
  const testing::CliResult bench_help = testing::runCli("bench --help");
  EXPECT_EQ(bench_help.code, 0) << bench_help.output;
  EXPECT_NE(bench_help.output.find("  sim "), std::string::npos) << bench_help.output;
  EXPECT_NE(bench_help.output.find("  hlm "), std::string::npos) << bench_help.output;
  // A plugin's bench command beside the CLI's own.
  const testing::CliResult bench = testing::runCli("bench hlm --help");
  EXPECT_EQ(bench.code, 0) << bench.output;
  EXPECT_NE(bench.output.find("--models"), std::string::npos) << bench.output;
}

}  // namespace
}  // namespace navbench
