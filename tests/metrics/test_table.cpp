// Aggregation and the paper-layout table against hand-computed numbers, with
// the md, csv and latex outputs of a small fixture checked exactly.
#include "metrics/Aggregate.h"
#include "metrics/Summary.h"
#include "metrics/Table.h"
#include "core/Error.h"
#include "metrics/MetricsFixtures.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <random>

using namespace navbench::metrics;
using navbench::testing::record;

namespace {
constexpr auto S = PathType::Straight;
constexpr auto C = PathType::Curved;
constexpr auto E = Difficulty::Easy;
constexpr auto M = Difficulty::Medium;
constexpr auto H = Difficulty::Hard;

// Agent a: straight easy {S spl 1.0, F} -> 50 / 50; straight medium
// {S 0.5, S 0.25, F} -> 66.67 / 25; straight hard {F} -> 0 / 0; average
// (50 + 66.67 + 0)/3 = 38.89 and (50 + 25 + 0)/3 = 25. Curved easy {S 0.8} plus
// one invalid episode (excluded) -> 100 / 80; curved medium and hard empty, so
// no curved average. Agent b: straight easy {S 0.49, F, F, F} -> 25 / 12.25
// (prints 12.3); nothing else, so no averages.
std::vector<EpisodeResult> fixture() {
  std::vector<EpisodeResult> r{
      record("a", S, E, "1", true, 1.0),  record("a", S, E, "2", false, 0.0),
      record("a", S, M, "3", true, 0.5),  record("a", S, M, "4", true, 0.25),
      record("a", S, M, "5", false, 0.0), record("a", S, H, "6", false, 0.0),
      record("a", C, E, "7", true, 0.8),
      record("b", S, E, "1", true, 0.49), record("b", S, E, "2", false, 0.0),
      record("b", S, E, "3", false, 0.0), record("b", S, E, "4", false, 0.0),
  };
  auto invalid = record("a", C, E, "8", false, 0.0);
  invalid.termination = Termination::InvalidEpisode;
  invalid.length_shortest = 0.0;
  r.insert(r.begin() + 3, invalid);
  return r;
}
}  // namespace

TEST(Aggregate, CellsMatchHandComputedNumbers) {
  const auto rows = aggregate(fixture());
  ASSERT_EQ(rows.size(), 2u);
  const TableRow& a = rows[0];
  EXPECT_EQ(a.agent, "a");
  EXPECT_EQ(a.at(S, Column::Easy).episodes, 2);
  EXPECT_DOUBLE_EQ(a.at(S, Column::Easy).success, 50.0);
  EXPECT_DOUBLE_EQ(a.at(S, Column::Easy).spl, 50.0);
  EXPECT_EQ(a.at(S, Column::Medium).episodes, 3);
  EXPECT_NEAR(a.at(S, Column::Medium).success, 200.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.at(S, Column::Medium).spl, 25.0);
  EXPECT_DOUBLE_EQ(a.at(S, Column::Hard).success, 0.0);
  EXPECT_EQ(a.at(S, Column::Average).episodes, 6);
  EXPECT_NEAR(a.at(S, Column::Average).success, (50.0 + 200.0 / 3.0) / 3.0, 1e-12);
  EXPECT_NEAR(a.at(S, Column::Average).spl, 25.0, 1e-12);
  EXPECT_EQ(a.at(C, Column::Easy).episodes, 1);
  EXPECT_EQ(a.at(C, Column::Easy).invalid, 1);
  EXPECT_DOUBLE_EQ(a.at(C, Column::Easy).spl, 80.0);
  EXPECT_TRUE(a.at(C, Column::Medium).empty());
  EXPECT_TRUE(std::isnan(a.at(C, Column::Medium).success));
  // Curved medium and hard are empty: no Average (it would not compare with the paper's).
  EXPECT_TRUE(std::isnan(a.at(C, Column::Average).success));
  EXPECT_EQ(a.at(C, Column::Average).invalid, 1);
  const TableRow& b = rows[1];
  EXPECT_DOUBLE_EQ(b.at(S, Column::Easy).success, 25.0);
  EXPECT_NEAR(b.at(S, Column::Easy).spl, 12.25, 1e-12);
  EXPECT_TRUE(b.at(C, Column::Average).empty());
}

TEST(Aggregate, AverageIsTheMeanOfDifficultiesNotPooled) {
  // easy 1/1, medium 1/2, hard 0/3: paper-style average (100 + 50 + 0)/3 = 50%;
  // pooled over the 6 episodes it would be 33.3%.
  const auto rows = aggregate({record("x", S, E, "1", true, 1.0), record("x", S, M, "5", true, 0.5),
                               record("x", S, M, "6", false, 0), record("x", S, H, "2", false, 0),
                               record("x", S, H, "3", false, 0), record("x", S, H, "4", false, 0)});
  EXPECT_DOUBLE_EQ(rows[0].at(S, Column::Average).success, 50.0);
  EXPECT_DOUBLE_EQ(rows[0].at(S, Column::Average).spl, (100.0 + 25.0 + 0.0) / 3.0);
  EXPECT_EQ(rows[0].at(S, Column::Average).episodes, 6);
}

TEST(Aggregate, ResultDoesNotDependOnRecordOrder) {
  auto records = fixture();
  const std::string expected = formatTable(aggregate(records), TableFormat::Csv);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 5; ++i) {
    std::shuffle(records.begin(), records.end(), rng);
    // Agent order follows first appearance; compare per-agent cells via CSV lines.
    auto rows = aggregate(records);
    std::sort(rows.begin(), rows.end(), [](auto& x, auto& y) { return x.agent < y.agent; });
    EXPECT_EQ(formatTable(rows, TableFormat::Csv), expected);
  }
}

TEST(Table, FormatPercentRoundsHalfAwayFromZero) {
  EXPECT_EQ(formatPercent(12.25), "12.3");
  EXPECT_EQ(formatPercent(100.0 * 0.49 / 4.0), "12.3");
  EXPECT_EQ(formatPercent(66.66666), "66.7");
  EXPECT_EQ(formatPercent(0.0), "0.0");
  EXPECT_EQ(formatPercent(0.04), "0.0");
  EXPECT_EQ(formatPercent(100.0), "100.0");
  EXPECT_EQ(formatPercent(std::nan("")), "-");
}

TEST(Table, MarkdownExact) {
  const std::string expected =
      "| Path | Agent | Easy Succ | Easy SPL | Medium Succ | Medium SPL | Hard Succ | Hard SPL | Average Succ | Average SPL |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"
      "| Straight | a | 50.0 | 50.0 | 66.7 | 25.0 | 0.0 | 0.0 | 38.9 | 25.0 |\n"
      "| Straight | b | 25.0 | 12.3 | - | - | - | - | - | - |\n"
      "| Curved | a | 100.0 | 80.0 | - | - | - | - | - | - |\n";  // b has no curved records: no row
  EXPECT_EQ(formatTable(aggregate(fixture()), TableFormat::Markdown), expected);
}

TEST(Table, CsvExact) {
  const std::string expected =
      "agent,path_type,difficulty,episodes,success,spl\n"
      "a,straight,easy,2,50.0,50.0\n"
      "a,straight,medium,3,66.7,25.0\n"
      "a,straight,hard,1,0.0,0.0\n"
      "a,straight,average,6,38.9,25.0\n"
      "a,curved,easy,1,100.0,80.0\n"
      "b,straight,easy,4,25.0,12.3\n";
  EXPECT_EQ(formatTable(aggregate(fixture()), TableFormat::Csv), expected);
}

TEST(Table, LatexExact) {
  const std::string expected =
      "\\begin{tabular}{|l|cc|cc|cc||cc|}\n"
      "\\hline\n"
      "Agent & \\multicolumn{2}{c|}{Easy} & \\multicolumn{2}{c|}{Medium} & "
      "\\multicolumn{2}{c||}{Hard} & \\multicolumn{2}{c|}{Average} \\\\\n"
      " & Succ$\\uparrow$ & SPL$\\uparrow$ & Succ$\\uparrow$ & SPL$\\uparrow$ & Succ$\\uparrow$ & "
      "SPL$\\uparrow$ & Succ$\\uparrow$ & SPL$\\uparrow$ \\\\\n"
      "\\hline\n"
      "\\multicolumn{9}{|l|}{\\textbf{Straight}} \\\\\n"
      "\\hline\n"
      "a & 50.0 & 50.0 & 66.7 & 25.0 & 0.0 & 0.0 & 38.9 & 25.0 \\\\\n"
      "b & 25.0 & 12.3 & - & - & - & - & - & - \\\\\n"
      "\\hline\n"
      "\\multicolumn{9}{|l|}{\\textbf{Curved}} \\\\\n"
      "\\hline\n"
      "a & 100.0 & 80.0 & - & - & - & - & - & - \\\\\n"
      "\\hline\n"
      "\\end{tabular}\n";
  EXPECT_EQ(formatTable(aggregate(fixture()), TableFormat::Latex), expected);
}

TEST(Table, NamesAreEscapedPerFormat) {
  TableRow row;
  row.agent = "my_agent, v2 | 50%";
  row.at(S, Column::Easy) = Cell{1, 0, 100.0, 90.0};
  row.at(S, Column::Medium) = Cell{1, 0, 0.0, 0.0};
  row.at(S, Column::Hard) = Cell{1, 0, 0.0, 0.0};
  fillAverages(row);
  const std::vector<TableRow> rows{row};
  EXPECT_NE(formatTable(rows, TableFormat::Csv).find("\"my_agent, v2 | 50%\",straight,easy,1,100.0,90.0"),
            std::string::npos);
  EXPECT_NE(formatTable(rows, TableFormat::Latex).find("my\\_agent, v2 | 50\\%"), std::string::npos);
  EXPECT_NE(formatTable(rows, TableFormat::Markdown).find("my_agent, v2 \\| 50%"), std::string::npos);
}

TEST(Table, HtmlMarksEveryNumberAndThePublishedRows) {
  TableRow row;
  row.agent = "a<b>";
  row.at(PathType::Straight, Column::Easy) = {2, 0, 50.0, 25.0};
  TableRow paper;
  paper.agent = "X (paper)";
  paper.at(PathType::Curved, Column::Hard) = {kUnknownEpisodes, 0, 12.34, 5.0};
  paper.at(PathType::Curved, Column::Average) = {kUnknownEpisodes, 0, 10.0, 4.0};
  const std::string html = formatTable({row, paper}, TableFormat::Html);
  EXPECT_NE(html.find("<td data-agent=\"a&lt;b&gt;\" data-path=\"straight\" data-column=\"easy\" data-metric=\"succ\">50.0</td>"),
            std::string::npos) << html;
  EXPECT_NE(html.find("data-metric=\"spl\">25.0</td>"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"paper\"><td class=\"agent\">X (paper)</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("data-column=\"hard\" data-metric=\"succ\">12.3</td>"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);  // escaped
}

TEST(Table, FormatNames) {
  EXPECT_EQ(parseTableFormat("latex"), TableFormat::Latex);
  EXPECT_EQ(tableFormatName(TableFormat::Markdown), "md");
  EXPECT_EQ(parseTableFormat("html"), TableFormat::Html);
  EXPECT_THROW(parseTableFormat("docx"), navbench::Error);
  EXPECT_EQ(parseColumn("average"), Column::Average);
  EXPECT_THROW(parseColumn("extreme"), navbench::Error);
}

TEST(Summary, CountsTerminationsAndCells) {
  auto records = fixture();
  records[1].termination = Termination::StoppedFar;  // a straight easy #2
  records[1].stop_called = true;
  const auto j = nlohmann::json::parse(summaryJson(records));
  EXPECT_EQ(j["records"], 12);
  ASSERT_EQ(j["agents"].size(), 2u);
  const auto& a = j["agents"][0];
  EXPECT_EQ(a["agent"], "a");
  EXPECT_EQ(a["episodes"], 7);
  EXPECT_EQ(a["invalid"], 1);
  EXPECT_EQ(a["terminations"]["success"], 4);
  EXPECT_EQ(a["terminations"]["stopped_far"], 1);
  EXPECT_EQ(a["terminations"]["timeout"], 2);
  EXPECT_EQ(a["terminations"]["invalid_episode"], 1);
  EXPECT_EQ(a["table"]["straight"]["medium"]["episodes"], 3);
  EXPECT_DOUBLE_EQ(a["table"]["straight"]["easy"]["spl"].get<double>(), 50.0);
  EXPECT_TRUE(a["table"]["curved"]["hard"]["success"].is_null());
  EXPECT_NEAR(a["table"]["straight"]["average"]["success"].get<double>(), (50.0 + 200.0 / 3.0) / 3.0, 1e-12);
  // Fixture steps: 20 per success, 500 per failure; a has 4 successes, 3 failures.
  EXPECT_NEAR(a["mean_steps"].get<double>(), (4 * 20.0 + 3 * 500.0) / 7.0, 1e-12);
}

TEST(Summary, WritesSummaryJson) {
  navbench::testing::ScratchDir dir("summary");
  writeSummary(dir.path(), fixture());
  std::ifstream in(dir.path() / kSummaryFileName);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["agents"][1]["agent"], "b");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "summary.json.tmp"));
}

namespace {
// The fixture's rows in the Table 2 layout: a ran with MPM H, WayNet RGBD-M,
// worker Cl; b has no such modules ("-").
std::vector<AblationRow> ablationFixture() {
  const auto rows = aggregate(fixture());
  return {{Ablation{"H", "RGBD-M", "Cl"}, rows[0]}, {Ablation{}, rows[1]}};
}
}  // namespace

TEST(AblationTable, MarkdownExact) {
  const std::string expected =
      "| Path | MPM | WayNet | LLW | Agent | Easy Succ | Easy SPL | Medium Succ | Medium SPL | Hard Succ | "
      "Hard SPL | Average Succ | Average SPL |\n"
      "|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"
      "| Straight | H | RGBD-M | Cl | a | 50.0 | 50.0 | 66.7 | 25.0 | 0.0 | 0.0 | 38.9 | 25.0 |\n"
      "| Straight | - | - | - | b | 25.0 | 12.3 | - | - | - | - | - | - |\n"
      "| Curved | H | RGBD-M | Cl | a | 100.0 | 80.0 | - | - | - | - | - | - |\n";
  EXPECT_EQ(formatAblationTable(ablationFixture(), TableFormat::Markdown), expected);
}

TEST(AblationTable, CsvExact) {
  const std::string expected =
      "mpm,waynet,llw,agent,path_type,difficulty,episodes,success,spl\n"
      "H,RGBD-M,Cl,a,straight,easy,2,50.0,50.0\n"
      "H,RGBD-M,Cl,a,straight,medium,3,66.7,25.0\n"
      "H,RGBD-M,Cl,a,straight,hard,1,0.0,0.0\n"
      "H,RGBD-M,Cl,a,straight,average,6,38.9,25.0\n"
      "H,RGBD-M,Cl,a,curved,easy,1,100.0,80.0\n"
      "-,-,-,b,straight,easy,4,25.0,12.3\n";
  EXPECT_EQ(formatAblationTable(ablationFixture(), TableFormat::Csv), expected);
}

TEST(AblationTable, LatexExact) {
  const std::string expected =
      "\\begin{tabular}{|c|c|c|l|cc|cc|cc||cc|}\n"
      "\\hline\n"
      "MPM & WayNet & LLW & Agent & \\multicolumn{2}{c|}{Easy} & \\multicolumn{2}{c|}{Medium} & "
      "\\multicolumn{2}{c||}{Hard} & \\multicolumn{2}{c|}{Average} \\\\\n"
      " & & & & Succ$\\uparrow$ & SPL$\\uparrow$ & Succ$\\uparrow$ & SPL$\\uparrow$ & Succ$\\uparrow$ & "
      "SPL$\\uparrow$ & Succ$\\uparrow$ & SPL$\\uparrow$ \\\\\n"
      "\\hline\n"
      "\\multicolumn{12}{|l|}{\\textbf{Straight}} \\\\\n"
      "\\hline\n"
      "H & RGBD-M & Cl & a & 50.0 & 50.0 & 66.7 & 25.0 & 0.0 & 0.0 & 38.9 & 25.0 \\\\\n"
      "- & - & - & b & 25.0 & 12.3 & - & - & - & - & - & - \\\\\n"
      "\\hline\n"
      "\\multicolumn{12}{|l|}{\\textbf{Curved}} \\\\\n"
      "\\hline\n"
      "H & RGBD-M & Cl & a & 100.0 & 80.0 & - & - & - & - & - & - \\\\\n"
      "\\hline\n"
      "\\end{tabular}\n";
  EXPECT_EQ(formatAblationTable(ablationFixture(), TableFormat::Latex), expected);
}

TEST(AblationTable, JsonLeadsEachRowWithItsModules) {
  const auto j = nlohmann::ordered_json::parse(ablationTableJson(ablationFixture()));
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["mpm"], "H");
  EXPECT_EQ(j[0]["waynet"], "RGBD-M");
  EXPECT_EQ(j[0]["llw"], "Cl");
  EXPECT_EQ(j[0]["agent"], "a");
  EXPECT_EQ(j[0]["straight"]["medium"]["episodes"], 3);
  EXPECT_EQ(j[1]["mpm"], "-");
  EXPECT_EQ(j[0].begin().key(), "mpm");
}

TEST(AblationTable, ModulesAreTheRunsTableColumns) {
  EXPECT_EQ(ablationOfColumns({{"mpm", "H"}, {"waynet", "RGBD-M"}, {"llw", "Cl"}}), (Ablation{"H", "RGBD-M", "Cl"}));
  EXPECT_EQ(ablationOfColumns({{"waynet", "3 RGBD"}}), (Ablation{"-", "3 RGBD", "-"}));
  EXPECT_EQ(ablationOfColumns({}), Ablation{});  // random, oracle: no modules
}
