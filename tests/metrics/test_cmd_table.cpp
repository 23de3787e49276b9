// `navbench table` end to end through the CLI binary: the printed table equals
// the library's, --with-paper adds the published rows, and bad input (missing
// run dir, no log, empty log, malformed line) exits non-zero naming the file.
#include "metrics/Aggregate.h"
#include "metrics/RunLog.h"
#include "metrics/Table.h"
#include "metrics/MetricsFixtures.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

using namespace navbench::metrics;
using navbench::testing::record;
using navbench::testing::ScratchDir;

namespace {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CliResult runCli(const std::string& args, const ScratchDir& scratch) {
  const auto out_file = scratch.path() / "cli_stdout.txt";
  const auto err_file = scratch.path() / "cli_stderr.txt";
  const std::string command = std::string("'") + NAVBENCH_CLI + "' " + args + " >'" +
                              out_file.string() + "' 2>'" + err_file.string() + "'";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  return r;
}

std::vector<EpisodeResult> writeRun(const std::filesystem::path& run_dir, const std::string& agent) {
  std::vector<EpisodeResult> records{
      record(agent, PathType::Straight, Difficulty::Easy, "1", true, 0.9),
      record(agent, PathType::Straight, Difficulty::Medium, "2", false, 0.0),
      record(agent, PathType::Curved, Difficulty::Hard, "3", true, 0.4),
      record(agent, PathType::Curved, Difficulty::Hard, "4", false, 0.0),
  };
  RunLog log(run_dir, RunLog::Mode::Create, RunLog::Options{false});
  for (const auto& r : records) log.append(r);
  return records;
}

}  // namespace

TEST(CmdTable, PrintsTheLibraryTableInEveryFormat) {
  ScratchDir dir("cmd_table_ok");
  auto records = writeRun(dir.path() / "oracle_run", "oracle");
  const auto more = writeRun(dir.path() / "random_run", "random");
  records.insert(records.end(), more.begin(), more.end());
  const std::string dirs = "'" + (dir.path() / "oracle_run").string() + "' '" +
                           (dir.path() / "random_run").string() + "'";
  for (const auto& [flag, format] : {std::pair{"md", TableFormat::Markdown},
                                     std::pair{"csv", TableFormat::Csv},
                                     std::pair{"latex", TableFormat::Latex}}) {
    const CliResult r = runCli(std::string("table ") + dirs + " --format " + flag, dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, formatTable(aggregate(records), format)) << flag;
  }
  // Default format is md.
  EXPECT_EQ(runCli("table " + dirs, dir).out, formatTable(aggregate(records), TableFormat::Markdown));
}

TEST(CmdTable, WithPaperAddsPublishedRows) {
  ScratchDir dir("cmd_table_paper");
  writeRun(dir.path() / "run", "oracle");
  const CliResult r = runCli("table '" + (dir.path() / "run").string() + "' --format csv --with-paper", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("agent,path_type,difficulty,episodes,success,spl\noracle,", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("FeudalNav (paper),straight,easy,,82.6,75.0\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FeudalNav (paper),curved,average,,60.2,39.1\n"), std::string::npos);
  EXPECT_EQ(r.out.find("ablation"), std::string::npos);
  const CliResult ablation =
      runCli("table '" + (dir.path() / "run").string() + "' --with-ablation", dir);
  ASSERT_EQ(ablation.exit_code, 0) << ablation.err;
  EXPECT_NE(ablation.out.find("FeudalNav ablation: MPM=H WayNet=RGBD-M LLW=Cl (paper)"), std::string::npos);
  // --json: unrounded cells, null episodes for published rows.
  const CliResult json = runCli("table '" + (dir.path() / "run").string() + "' --json --with-paper", dir);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j[0]["agent"], "oracle");
  EXPECT_DOUBLE_EQ(j[0]["straight"]["easy"]["spl"].get<double>(), 90.0);
  EXPECT_EQ(j[0]["straight"]["easy"]["episodes"], 1);
  EXPECT_EQ(j[10]["agent"], "FeudalNav (paper)");
  EXPECT_TRUE(j[10]["curved"]["average"]["episodes"].is_null());
  EXPECT_DOUBLE_EQ(j[10]["curved"]["average"]["success"].get<double>(), 60.2);
}

TEST(CmdTable, SameAgentInTwoRunsIsLabelledByTheDirectorysName) {
  ScratchDir dir("cmd_table_clash");
  writeRun(dir.path() / "a", "oracle");
  writeRun(dir.path() / "b", "oracle");
  writeRun(dir.path() / "c", "random");
  const CliResult r = runCli("table '" + (dir.path() / "a").string() + "' '" +
                                 (dir.path() / "b").string() + "/' '" + (dir.path() / "c").string() +
                                 "' --format csv", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\noracle (a),straight,easy,1,100.0,90.0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\noracle (b),"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nrandom,"), std::string::npos) << r.out;
  // Only the name: a table carries no machine path.
  EXPECT_EQ(r.out.find(dir.path().string()), std::string::npos) << r.out;
}

TEST(CmdTable, TruncatedTailIsAWarningNotAFailure) {
  ScratchDir dir("cmd_table_tail");
  writeRun(dir.path() / "run", "oracle");
  std::ofstream(dir.path() / "run" / kRunLogFileName, std::ios::app) << "{\"episode_id\": \"9";
  const CliResult r = runCli("table '" + (dir.path() / "run").string() + "' --format csv", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("episodes.jsonl:5"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("oracle,straight,easy,1,100.0,90.0"), std::string::npos) << r.out;
}

TEST(CmdTable, BadInputExitsNonZeroNamingTheProblem) {
  ScratchDir dir("cmd_table_bad");
  // Missing run directory.
  const auto missing = dir.path() / "no_such_run";
  CliResult r = runCli("table '" + missing.string() + "'", dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no_such_run"), std::string::npos) << r.err;

  // A directory without episodes.jsonl.
  std::filesystem::create_directories(dir.path() / "empty_dir");
  r = runCli("table '" + (dir.path() / "empty_dir").string() + "'", dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("empty_dir/episodes.jsonl"), std::string::npos) << r.err;

  // An empty log.
  std::filesystem::create_directories(dir.path() / "no_records");
  std::ofstream(dir.path() / "no_records" / kRunLogFileName).close();
  r = runCli("table '" + (dir.path() / "no_records").string() + "'", dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no episode records"), std::string::npos) << r.err;

  // A malformed record on line 2.
  writeRun(dir.path() / "corrupt", "oracle");
  const auto log = dir.path() / "corrupt" / kRunLogFileName;
  std::string text = slurp(log);
  const std::size_t second = text.find('\n') + 1;
  text.replace(second, text.find('\n', second) - second, "{\"episode_id\": 1, oops}");
  std::ofstream(log, std::ios::binary | std::ios::trunc) << text;
  r = runCli("table '" + (dir.path() / "corrupt").string() + "'", dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("corrupt/episodes.jsonl:2"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  // A record that parses but breaks the rules (spl > 0 on a failure).
  writeRun(dir.path() / "inconsistent", "oracle");
  const auto log2 = dir.path() / "inconsistent" / kRunLogFileName;
  text = slurp(log2);
  const std::size_t at = text.find("\"spl\":0.0");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 9, "\"spl\":0.3");
  std::ofstream(log2, std::ios::binary | std::ios::trunc) << text;
  r = runCli("table '" + (dir.path() / "inconsistent").string() + "'", dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("inconsistent/episodes.jsonl:2"), std::string::npos) << r.err;

  // Unknown format and no run dir at all: CLI usage errors.
  writeRun(dir.path() / "fine", "oracle");
  EXPECT_NE(runCli("table '" + (dir.path() / "fine").string() + "' --format docx", dir).exit_code, 0);
  EXPECT_NE(runCli("table", dir).exit_code, 0);
}

namespace {
// A run directory of `agent` with the fixture's records and a config.yaml
// holding `columns` (YAML lines under table_columns, as the evaluator records
// the agent's module labels; "" for none).
std::vector<EpisodeResult> writeConfiguredRun(const std::filesystem::path& run_dir, const std::string& agent,
                                              const std::string& columns) {
  auto records = writeRun(run_dir, agent);
  std::ofstream(run_dir / "config.yaml") << "agent: " << agent << "\nagent_options: {}\n"
                                         << (columns.empty() ? "" : "table_columns:\n" + columns)
                                         << "privileged: false\nthreads: 1\n";
  return records;
}
}  // namespace

TEST(CmdTable, Table2LeadsRowsWithTheRunsModulesInThePapersOrder) {
  ScratchDir dir("cmd_table_2");
  const auto h = dir.path() / "h_rgbdm_cl";
  const auto none = dir.path() / "none_rgb_det";
  const auto random = dir.path() / "random";
  const auto h_records = writeConfiguredRun(h, "feudalnav", "  mpm: H\n  waynet: RGBD-M\n  llw: Cl\n");
  const auto none_records = writeConfiguredRun(none, "feudalnav_det", "  mpm: \"-\"\n  waynet: RGB\n  llw: Det\n");
  const auto random_records = writeConfiguredRun(random, "random", "");
  // Given random, H/RGBD-M/Cl, -/RGB/Det; printed in the paper's order
  // (-/RGB/Det is its first row, H/RGBD-M/Cl its tenth), random (no modules) last.
  const std::string dirs = "'" + random.string() + "' '" + h.string() + "' '" + none.string() + "'";
  const auto row = [](const std::vector<EpisodeResult>& records) { return aggregate(records).at(0); };
  const std::vector<AblationRow> expected{{Ablation{"-", "RGB", "Det"}, row(none_records)},
                                          {Ablation{"H", "RGBD-M", "Cl"}, row(h_records)},
                                          {Ablation{}, row(random_records)}};
  for (const auto& [flag, format] : {std::pair{"md", TableFormat::Markdown}, std::pair{"csv", TableFormat::Csv},
                                     std::pair{"latex", TableFormat::Latex}}) {
    const CliResult r = runCli("table --table 2 " + dirs + " --format " + flag, dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, formatAblationTable(expected, format)) << flag;
  }
  // Hand-computed: writeRun gives straight easy 1/1 success, SPL 0.9; medium 0/1; curved hard 1/2, SPL 0.4.
  const CliResult csv = runCli("table --table 2 " + dirs + " --format csv", dir);
  EXPECT_EQ(csv.out.rfind("mpm,waynet,llw,agent,path_type,difficulty,episodes,success,spl\n"
                          "-,RGB,Det,feudalnav_det,straight,easy,1,100.0,90.0\n"
                          "-,RGB,Det,feudalnav_det,straight,medium,1,0.0,0.0\n"
                          "-,RGB,Det,feudalnav_det,curved,hard,2,50.0,20.0\n"
                          "H,RGBD-M,Cl,feudalnav,straight,easy,1,100.0,90.0\n",
                          0),
            0u)
      << csv.out;
  EXPECT_NE(csv.out.find("\n-,-,-,random,curved,hard,2,50.0,20.0\n"), std::string::npos) << csv.out;
  EXPECT_EQ(csv.out.find("(paper)"), std::string::npos);
}

TEST(CmdTable, Table2LabelsOnlyRowsItsModulesCannotTellApart) {
  ScratchDir dir("cmd_table_2_clash");
  writeConfiguredRun(dir.path() / "h1", "feudalnav", "  mpm: H\n  waynet: RGBD-M\n  llw: Cl\n");
  writeConfiguredRun(dir.path() / "h2", "feudalnav", "  mpm: H\n  waynet: RGBD-M\n  llw: Cl\n");
  writeConfiguredRun(dir.path() / "c", "feudalnav", "  mpm: C\n  waynet: RGBD-M\n  llw: Det\n");
  const auto run = [&](const char* name) { return "'" + (dir.path() / name).string() + "' "; };
  const CliResult r = runCli("table --table 2 " + run("h1") + run("h2") + run("c") + "--format csv", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\nH,RGBD-M,Cl,feudalnav (h1),straight,easy,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nH,RGBD-M,Cl,feudalnav (h2),straight,easy,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nC,RGBD-M,Det,feudalnav,straight,easy,"), std::string::npos) << r.out;
}

TEST(CmdTable, Table2WithPaperAddsThePublishedAblationRows) {
  ScratchDir dir("cmd_table_2_paper");
  writeConfiguredRun(dir.path() / "run", "feudalnav", "  mpm: H\n  waynet: RGBD-M\n  llw: Cl\n");
  const std::string run = "'" + (dir.path() / "run").string() + "'";
  const CliResult r = runCli("table " + run + " --table 2 --format csv --with-paper", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("mpm,waynet,llw,agent,path_type,difficulty,episodes,success,spl\n"
                        "H,RGBD-M,Cl,feudalnav,straight,easy,1,100.0,90.0\n", 0), 0u) << r.out;
  // The bold row: straight average 67.54 / 55.52 prints 67.5 / 55.5.
  EXPECT_NE(r.out.find("\nH,RGBD-M,Cl,FeudalNav (paper),straight,average,,67.5,55.5\n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\n-,3 RGBD,Det,FeudalNav (paper),curved,average,,29.3,9.8\n"), std::string::npos);
  EXPECT_NE(r.out.find("\nC,3 RGBD-M,Det,FeudalNav (paper),straight,easy,,65.9,48.5\n"), std::string::npos);
  // 11 published rows x 8 cells, plus ours (3 cells) and the header.
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1 + 3 + 11 * 8);
  // Table 1's published rows are not Table 2's.
  EXPECT_EQ(r.out.find("SLING"), std::string::npos);
  const CliResult md = runCli("table " + run + " --table 2 --with-paper", dir);
  ASSERT_EQ(md.exit_code, 0) << md.err;
  EXPECT_NE(md.out.find("| Straight | H | RGBD-M | Cl | FeudalNav (paper) | 82.6 | 75.0 | 71.0 | 57.4 | 49.0 | "
                        "34.2 | 67.5 | 55.5 |\n"),
            std::string::npos)
      << md.out;
  const CliResult json = runCli("table " + run + " --table 2 --json --with-paper", dir);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.size(), 12u);
  EXPECT_EQ(j[0]["agent"], "feudalnav");
  EXPECT_EQ(j[0]["llw"], "Cl");
  EXPECT_EQ(j[11]["waynet"], "3 RGBD-M");
  EXPECT_DOUBLE_EQ(j[10]["straight"]["average"]["success"].get<double>(), 67.54);
}

TEST(CmdTable, Table2BadConfigExitsNonZeroNamingTheFile) {
  ScratchDir dir("cmd_table_2_bad");
  const auto table2 = [&](const std::filesystem::path& run) {
    return runCli("table --table 2 '" + run.string() + "'", dir);
  };
  // No config.yaml (Table 1 does not need one).
  writeRun(dir.path() / "no_config", "feudalnav");
  CliResult r = table2(dir.path() / "no_config");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no_config/config.yaml"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(runCli("table '" + (dir.path() / "no_config").string() + "'", dir).exit_code, 0);

  // Not YAML.
  writeRun(dir.path() / "not_yaml", "feudalnav");
  std::ofstream(dir.path() / "not_yaml" / "config.yaml") << "agent: [feudalnav\nagent_options: {mpm: H\n";
  r = table2(dir.path() / "not_yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("not_yaml/config.yaml is not valid YAML"), std::string::npos) << r.err;

  // agent_options missing, or not a mapping.
  writeRun(dir.path() / "no_options", "feudalnav");
  std::ofstream(dir.path() / "no_options" / "config.yaml") << "agent: feudalnav\n";
  r = table2(dir.path() / "no_options");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no_options/config.yaml: 'agent_options'"), std::string::npos) << r.err;
  writeRun(dir.path() / "options_list", "feudalnav");
  std::ofstream(dir.path() / "options_list" / "config.yaml") << "agent: feudalnav\nagent_options: [H, rgbd-m]\n";
  r = table2(dir.path() / "options_list");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("options_list/config.yaml: 'agent_options'"), std::string::npos) << r.err;

  // table_columns that is not a mapping of labels: file and field named.
  writeRun(dir.path() / "bad_columns", "feudalnav");
  std::ofstream(dir.path() / "bad_columns" / "config.yaml") << "agent: feudalnav\nagent_options: {}\ntable_columns: [H]\n";
  r = table2(dir.path() / "bad_columns");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad_columns/config.yaml: 'table_columns' must be a mapping"), std::string::npos) << r.err;

  // --with-ablation belongs to Table 1; only tables 1 and 2 exist.
  writeConfiguredRun(dir.path() / "fine", "feudalnav", "  mpm: H\n");
  r = runCli("table --table 2 --with-ablation '" + (dir.path() / "fine").string() + "'", dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--with-paper"), std::string::npos) << r.err;
  EXPECT_NE(runCli("table --table 3 '" + (dir.path() / "fine").string() + "'", dir).exit_code, 0);
  EXPECT_EQ(table2(dir.path() / "fine").exit_code, 0);
}

// `navbench failures`: the classes of a hand-built run through the CLI, and a
// log written before failure accounting named as such.
TEST(CmdFailures, PrintsEachAgentsClassesAndRefusesUnmeasuredRecords) {
  const ScratchDir scratch("cmd_failures");
  const auto dir = scratch.path() / "run";
  {
    EpisodeResult ok = record("fn", PathType::Straight, Difficulty::Easy, "1", true, 0.9);
    ok.min_distance_to_goal = 0.5;
    ok.first_step_within_success = 9;
    EpisodeResult missed = record("fn", PathType::Straight, Difficulty::Easy, "2", false, 0.0);
    missed.steps = 500;
    missed.min_distance_to_goal = 0.6;
    missed.first_step_within_success = 40;
    missed.goal_in_view_within_success = true;
    RunLog log(dir, RunLog::Mode::Create, RunLog::Options{false});
    log.append(ok);
    log.append(missed);
  }
  const CliResult r = runCli("failures '" + dir.string() + "' --json", scratch);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["agents"][0]["agent"], "fn");
  EXPECT_DOUBLE_EQ(j["agents"][0]["splits"]["straight/easy"]["success"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["agents"][0]["splits"]["straight/easy"]["recognition_miss"].get<double>(), 0.5);
  const CliResult text = runCli("failures '" + dir.string() + "'", scratch);
  EXPECT_NE(text.out.find("recognition_miss"), std::string::npos) << text.out;

  const auto old = scratch.path() / "old";
  writeRun(old, "random");  // records without min_distance_to_goal
  const CliResult bad = runCli("failures '" + old.string() + "'", scratch);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("episodes.jsonl"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("predates failure accounting"), std::string::npos) << bad.err;
}
