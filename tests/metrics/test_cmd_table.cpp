// `navbench table` end to end through the CLI binary: the printed table equals
// the library's, --with-paper adds the published rows, and bad input (missing
// run dir, no log, empty log, malformed line) exits non-zero naming the file.
#include "metrics/Aggregate.h"
#include "metrics/RunLog.h"
#include "metrics/Table.h"
#include "metrics/MetricsFixtures.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

TEST(CmdTable, SameAgentInTwoRunsIsLabelledByDirectory) {
  ScratchDir dir("cmd_table_clash");
  writeRun(dir.path() / "a", "oracle");
  writeRun(dir.path() / "b", "oracle");
  const CliResult r = runCli("table '" + (dir.path() / "a").string() + "' '" +
                                 (dir.path() / "b").string() + "' --format csv", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("oracle (" + (dir.path() / "a").string() + "),straight,easy,1,100.0,90.0"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("oracle (" + (dir.path() / "b").string() + "),"), std::string::npos);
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
  EXPECT_NE(runCli("table '" + (dir.path() / "fine").string() + "' --format html", dir).exit_code, 0);
  EXPECT_NE(runCli("table", dir).exit_code, 0);
}
