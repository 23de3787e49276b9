#pragma once
// The paper's published results (Table 1: tab:NRNSTable, Table 2:
// tab:ablationTable), transcribed into metrics/data/paper_results.csv and
// compiled into the library, so `navbench table --with-paper` works from any
// directory.
#include "metrics/Aggregate.h"
#include "metrics/Table.h"

#include <string>
#include <string_view>
#include <vector>

namespace navbench::metrics {

/// One published number pair: a cell of one of the paper's tables.
struct PaperResult {
  int table = 1;      ///< 1 = main comparison (Table 1), 2 = FeudalNav ablation (Table 2)
  std::string agent;  ///< method name as printed (Table 2: "FeudalNav ablation: MPM=.. WayNet=.. LLW=..")
  PathType path_type = PathType::Straight;
  Column column = Column::Easy;
  double success = 0.0;  ///< percent, as printed
  double spl = 0.0;      ///< percent, as printed
};

/// The embedded CSV text (header `table,agent,path_type,difficulty,success,spl`;
/// lines starting with '#' are comments).
std::string_view paperResultsCsv();

/// Parses CSV text in that layout; `source` names it in errors
/// ("SOURCE:LINE: ..."). Throws navbench::Error.
std::vector<PaperResult> parsePaperResults(std::string_view csv, std::string_view source);

/// The embedded results, parsed once.
const std::vector<PaperResult>& paperResults();

/// Table rows of one published table, in the paper's order, each agent name
/// followed by `suffix`; episode counts are kUnknownEpisodes.
std::vector<TableRow> paperTableRows(int table, std::string_view suffix = " (paper)");

/// The modules of a Table 2 row name, "FeudalNav ablation: MPM=M WayNet=W
/// LLW=L" (W may hold a space: "3 RGBD-M"). Throws navbench::Error naming
/// the name when it is not in that form.
Ablation parseAblationName(std::string_view name);

/// Table 2's rows in the paper's order, with their modules parsed from the
/// names, each labelled `agent` (the modules are in their own columns).
std::vector<AblationRow> paperAblationRows(std::string_view agent = "FeudalNav (paper)");

}  // namespace navbench::metrics
