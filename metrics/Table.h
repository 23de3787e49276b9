#pragma once
// The paper's Table 1 layout: one row per agent, blocks Straight and Curved,
// columns Easy/Medium/Hard/Average x Succ/SPL in percent with one decimal
// (rounded half away from zero, so 12.25 -> 12.3). Empty cells print "-";
// Average is empty unless all three difficulties have episodes.
//
//  md     one Markdown table; the first column names the block
//  csv    tidy: agent,path_type,difficulty,episodes,success,spl, one line per
//         (agent, path type, column) with a non-empty cell; difficulty is
//         easy, medium, hard or average; episodes is blank for published rows
//  latex  a tabular in the paper's column layout, one \multicolumn row per
//         block; needs no LaTeX package
//  html   a <table class="results">, a header row per block; each number's
//         <td> carries data-agent, data-path (straight, curved), data-column
//         (easy, medium, hard, average) and data-metric (succ, spl), and the
//         rows of published results class="paper"
//
// The paper's Table 2 layout (the FeudalNav ablation) is the same with three
// leading columns MPM, WayNet, LLW: in md after Path, in csv first
// (mpm,waynet,llw,agent,...), in latex before Agent.
#include "metrics/Aggregate.h"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace navbench::metrics {

enum class TableFormat { Markdown, Csv, Latex, Html };

/// Appended to the row label of an agent that read the true pose (as
/// NRNS's metric-map baseline did): fair, but not pose-free.
inline constexpr const char* kUsesPoseMark = " \u2020";
/// Appended to the row label of an agent that read privileged ground truth
/// (the oracle, FeudalNav's component oracles): an upper bound, not an entry.
inline constexpr const char* kPrivilegedMark = " \u2021";

/// "md", "csv", "latex", "html".
std::string_view tableFormatName(TableFormat format);
/// Inverse of tableFormatName; throws navbench::Error naming the value.
TableFormat parseTableFormat(std::string_view name);
/// Text with &, <, >, " and ' escaped for HTML.
std::string htmlEscape(const std::string& text);

/// A percentage with one decimal, "-" for NaN.
std::string formatPercent(double percent);

/// Renders rows in the given format; the text ends with a newline.
std::string formatTable(const std::vector<TableRow>& rows, TableFormat format);

/// FeudalNav's modules as the paper's Table 2 prints them; "-" where a row
/// has none (no memory proxy map; an agent without these modules).
struct Ablation {
  std::string mpm = "-";     ///< "-", "C", "A" or "H"
  std::string waynet = "-";  ///< "RGB", "RGBD", "3 RGBD", "RGBD-M" or "3 RGBD-M"
  std::string llw = "-";     ///< low-level worker: "Det" or "Cl"

  bool operator==(const Ablation& o) const { return mpm == o.mpm && waynet == o.waynet && llw == o.llw; }
};

/// One row of the Table 2 layout.
struct AblationRow {
  Ablation ablation;
  TableRow row;
};

/// Table 2's module columns of a run as its agent labelled them (the run's
/// config.yaml `table_columns`: "mpm", "waynet", "llw"); "-" where absent.
Ablation ablationOfColumns(const std::map<std::string, std::string>& columns);

/// Renders rows in the Table 2 layout; the text ends with a newline.
std::string formatAblationTable(const std::vector<AblationRow>& rows, TableFormat format);

}  // namespace navbench::metrics
