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
#include "metrics/Aggregate.h"

#include <string>
#include <vector>

namespace navbench::metrics {

enum class TableFormat { Markdown, Csv, Latex };

/// "md", "csv", "latex".
std::string_view tableFormatName(TableFormat format);
/// Inverse of tableFormatName; throws navbench::Error naming the value.
TableFormat parseTableFormat(std::string_view name);

/// A percentage with one decimal, "-" for NaN.
std::string formatPercent(double percent);

/// Renders rows in the given format; the text ends with a newline.
std::string formatTable(const std::vector<TableRow>& rows, TableFormat format);

}  // namespace navbench::metrics
