// The transcribed paper tables: spot checks against the paper's LaTeX, shape
// (8 numbers per row and block), internal consistency, and that the embedded
// copy is the file in the source tree.
#include "metrics/PaperResults.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <tuple>
#include <set>
#include <sstream>

using namespace navbench::metrics;

namespace {
const PaperResult& find(int table, const std::string& agent, PathType p, Column c) {
  for (const auto& r : paperResults()) {
    if (r.table == table && r.agent == agent && r.path_type == p && r.column == c) return r;
  }
  throw std::runtime_error("no paper result for " + agent);
}

std::string parseError(const std::string& csv) {
  try {
    parsePaperResults(csv, "test.csv");
  } catch (const navbench::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(PaperResults, SpotChecksAgainstThePaper) {
  const auto& s_easy = find(1, "FeudalNav", PathType::Straight, Column::Easy);
  EXPECT_DOUBLE_EQ(s_easy.success, 82.6);
  EXPECT_DOUBLE_EQ(s_easy.spl, 75.0);
  const auto& c_avg = find(1, "FeudalNav", PathType::Curved, Column::Average);
  EXPECT_DOUBLE_EQ(c_avg.success, 60.2);
  EXPECT_DOUBLE_EQ(c_avg.spl, 39.1);
  EXPECT_DOUBLE_EQ(find(1, "NRNS + SLING", PathType::Straight, Column::Easy).success, 85.3);
  EXPECT_DOUBLE_EQ(find(1, "OVRL* (53 GPU days)", PathType::Curved, Column::Hard).spl, 21.9);
  EXPECT_DOUBLE_EQ(find(1, "DDPPO (extra data + 100M steps)*", PathType::Curved, Column::Medium).success, 20.7);
  EXPECT_DOUBLE_EQ(find(1, "BC w/ ResNet + Metric Map", PathType::Curved, Column::Hard).spl, 0.2);
  const std::string official = "FeudalNav ablation: MPM=H WayNet=RGBD-M LLW=Cl";
  EXPECT_DOUBLE_EQ(find(2, official, PathType::Straight, Column::Easy).spl, 74.95);
  EXPECT_DOUBLE_EQ(find(2, official, PathType::Curved, Column::Hard).spl, 25.32);
  EXPECT_DOUBLE_EQ(find(2, "FeudalNav ablation: MPM=- WayNet=RGB LLW=Det", PathType::Curved,
                        Column::Average).success, 28.5);
  EXPECT_DOUBLE_EQ(find(2, "FeudalNav ablation: MPM=H WayNet=3 RGBD-M LLW=Cl", PathType::Straight,
                        Column::Hard).success, 9.18);
}

TEST(PaperResults, EveryRowHasEightNumbersInItsBlock) {
  // (table, agent, path type) -> columns seen.
  std::map<std::tuple<int, std::string, PathType>, std::set<Column>> rows;
  for (const auto& r : paperResults()) {
    auto& columns = rows[std::make_tuple(r.table, r.agent, r.path_type)];
    EXPECT_TRUE(columns.insert(r.column).second) << "duplicate cell " << r.agent;
  }
  std::map<std::pair<int, PathType>, int> per_block;
  for (const auto& [key, columns] : rows) {
    EXPECT_EQ(columns.size(), 4u) << std::get<1>(key);  // 4 columns x (succ, spl) = 8 numbers
    ++per_block[{std::get<0>(key), std::get<2>(key)}];
  }
  // Table 1: 10 methods on straight, 12 on curved (ZSEL and OVRL only curved).
  EXPECT_EQ((per_block[{1, PathType::Straight}]), 10);
  EXPECT_EQ((per_block[{1, PathType::Curved}]), 12);
  EXPECT_EQ((per_block[{2, PathType::Straight}]), 11);
  EXPECT_EQ((per_block[{2, PathType::Curved}]), 11);
  EXPECT_EQ(paperResults().size(), (10u + 12u + 11u + 11u) * 4u);
}

TEST(PaperResults, AveragesAndSplAreConsistentExceptThePapersOwnSlips) {
  // Kept as printed and documented in paper_results.csv.
  const std::set<std::string> average_slips{"FeudalNav ablation: MPM=C WayNet=RGBD-M LLW=Det"};
  const std::string spl_slip = "DDPPO (extra data + 50M steps)*";
  int checked = 0;
  for (const auto& avg : paperResults()) {
    if (avg.column != Column::Average) continue;
    double success = 0, spl = 0;
    for (Column c : {Column::Easy, Column::Medium, Column::Hard}) {
      const auto& cell = find(avg.table, avg.agent, avg.path_type, c);
      success += cell.success / 3.0;
      spl += cell.spl / 3.0;
    }
    const bool slip = average_slips.count(avg.agent) && avg.path_type == PathType::Straight;
    EXPECT_EQ(std::abs(success - avg.success) <= 0.1 && std::abs(spl - avg.spl) <= 0.1, !slip)
        << avg.table << " " << avg.agent << " " << pathTypeName(avg.path_type) << ": mean "
        << success << "/" << spl << " printed " << avg.success << "/" << avg.spl;
    ++checked;
  }
  EXPECT_EQ(checked, 44);
  for (const auto& r : paperResults()) {
    const bool slip = r.agent == spl_slip && r.path_type == PathType::Straight && r.column == Column::Hard;
    EXPECT_EQ(r.spl <= r.success, !slip) << r.agent << " " << columnName(r.column);
  }
}

TEST(PaperResults, EmbeddedCopyIsTheSourceFile) {
  std::ifstream in(std::string(NAVBENCH_TEST_DATA) + "/../../metrics/data/paper_results.csv",
                   std::ios::binary);
  ASSERT_TRUE(in);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), std::string(paperResultsCsv()));
}

TEST(PaperResults, TableRowsAreMarked) {
  const auto rows = paperTableRows(1);
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows.front().agent, "DDPPO (10M steps)* (paper)");
  EXPECT_EQ(rows[9].agent, "FeudalNav (paper)");
  EXPECT_DOUBLE_EQ(rows[9].at(PathType::Straight, Column::Medium).success, 71.0);
  EXPECT_EQ(rows[9].at(PathType::Straight, Column::Medium).episodes, kUnknownEpisodes);
  // ZSEL has only curved numbers.
  EXPECT_TRUE(std::isnan(rows[10].at(PathType::Straight, Column::Easy).success));
  EXPECT_EQ(paperTableRows(2).size(), 11u);
}

TEST(PaperResults, ParserErrorsNameSourceAndLine) {
  const std::string header = "table,agent,path_type,difficulty,success,spl\n";
  EXPECT_NE(parseError("a,b\n").find("test.csv:1: header"), std::string::npos);
  EXPECT_NE(parseError(header + "1,X,straight,easy,12.x,3\n").find("test.csv:2: success '12.x'"),
            std::string::npos)
      << parseError(header + "1,X,straight,easy,12.x,3\n");
  EXPECT_NE(parseError("# c\n" + header + "3,X,straight,easy,1,1\n").find("test.csv:3"), std::string::npos);
  EXPECT_NE(parseError(header + "1,X,diagonal,easy,1,1\n").find("diagonal"), std::string::npos);
  EXPECT_NE(parseError(header + "1,X,straight,easy,1\n").find("6 fields"), std::string::npos);
  EXPECT_NE(parseError("").find("no header"), std::string::npos);
  EXPECT_EQ(parsePaperResults(header + "1,\"A, b\",curved,hard,1.5,0.5\n", "t").at(0).agent, "A, b");
}

TEST(PaperResults, Table2RowsCarryTheirModulesInThePapersOrder) {
  const std::vector<AblationRow> rows = paperAblationRows();
  const std::vector<Ablation> expected{
      {"-", "RGB", "Det"},      {"-", "RGBD", "Det"},     {"-", "3 RGBD", "Det"},
      {"C", "RGBD-M", "Det"},   {"C", "3 RGBD-M", "Det"}, {"A", "RGBD-M", "Det"},
      {"A", "3 RGBD-M", "Det"}, {"H", "RGBD-M", "Det"},   {"H", "3 RGBD-M", "Det"},
      {"H", "RGBD-M", "Cl"},    {"H", "3 RGBD-M", "Cl"},
  };
  ASSERT_EQ(rows.size(), expected.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].ablation, expected[i]) << i;
    EXPECT_EQ(rows[i].row.agent, "FeudalNav (paper)");
  }
  // The bold row (the official FeudalNav): straight average 67.54 / 55.52.
  const AblationRow& official = rows[9];
  EXPECT_DOUBLE_EQ(official.row.at(PathType::Straight, Column::Average).success, 67.54);
  EXPECT_EQ(official.row.at(PathType::Straight, Column::Average).episodes, kUnknownEpisodes);
  const std::string csv = formatAblationTable({official}, TableFormat::Csv);
  EXPECT_NE(csv.find("H,RGBD-M,Cl,FeudalNav (paper),straight,average,,67.5,55.5\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("H,RGBD-M,Cl,FeudalNav (paper),curved,easy,,72.5,51.3\n"), std::string::npos) << csv;
}

TEST(PaperResults, AblationNamesParseOrFailNamingTheName) {
  EXPECT_EQ(parseAblationName("FeudalNav ablation: MPM=A WayNet=3 RGBD-M LLW=Det"),
            (Ablation{"A", "3 RGBD-M", "Det"}));
  for (const char* bad : {"FeudalNav", "FeudalNav ablation: MPM=H LLW=Cl",
                          "FeudalNav ablation: MPM= WayNet=RGB LLW=Det",
                          "FeudalNav ablation: MPM=H LLW=Cl WayNet=RGB"}) {
    try {
      parseAblationName(bad);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const navbench::Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}
