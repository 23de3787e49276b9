#include "metrics/Table.h"

#include "core/Error.h"

#include <cmath>

namespace navbench::metrics {

namespace {

constexpr std::string_view kFormatNames[] = {"md", "csv", "latex"};
constexpr const char* kBlockTitles[] = {"Straight", "Curved"};
constexpr const char* kColumnTitles[] = {"Easy", "Medium", "Hard", "Average"};

std::string markdownEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string latexEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': case '%': case '$': case '#': case '_': case '{': case '}':
        out += '\\';
        out += c;
        break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += c;
    }
  }
  return out;
}

// A row with no number at all in a block (a published method the paper only
// reports for curved paths) is left out of that block rather than shown as dashes.
bool blockEmpty(const TableRow& row, PathType p) {
  for (Column c : kColumns) {
    if (!std::isnan(row.at(p, c).success)) return false;
  }
  return true;
}

std::string markdown(const std::vector<TableRow>& rows) {
  std::string out = "| Path | Agent |";
  for (const char* title : kColumnTitles) out += fmt::format(" {0} Succ | {0} SPL |", title);
  out += "\n|---|---|";
  for (int i = 0; i < 4; ++i) out += "---:|---:|";
  out += "\n";
  for (PathType p : kPathTypes) {
    for (const TableRow& row : rows) {
      if (blockEmpty(row, p)) continue;
      out += fmt::format("| {} | {} |", kBlockTitles[static_cast<int>(p)], markdownEscape(row.agent));
      for (Column c : kColumns) {
        const Cell& cell = row.at(p, c);
        out += fmt::format(" {} | {} |", formatPercent(cell.success), formatPercent(cell.spl));
      }
      out += "\n";
    }
  }
  return out;
}

std::string csv(const std::vector<TableRow>& rows) {
  std::string out = "agent,path_type,difficulty,episodes,success,spl\n";
  for (const TableRow& row : rows) {
    for (PathType p : kPathTypes) {
      for (Column c : kColumns) {
        const Cell& cell = row.at(p, c);
        if (cell.empty() || std::isnan(cell.success)) continue;
        const std::string episodes =
            cell.episodes == kUnknownEpisodes ? std::string() : std::to_string(cell.episodes);
        out += fmt::format("{},{},{},{},{},{}\n", csvField(row.agent), pathTypeName(p),
                           columnName(c), episodes, formatPercent(cell.success),
                           formatPercent(cell.spl));
      }
    }
  }
  return out;
}

std::string latex(const std::vector<TableRow>& rows) {
  std::string out = "\\begin{tabular}{|l|cc|cc|cc||cc|}\n\\hline\n";
  out += "Agent";
  for (int i = 0; i < 4; ++i) {
    out += fmt::format(" & \\multicolumn{{2}}{{c{}|}}{{{}}}", i == 2 ? "|" : "", kColumnTitles[i]);
  }
  out += " \\\\\n";
  for (int i = 0; i < 4; ++i) out += " & Succ$\\uparrow$ & SPL$\\uparrow$";
  out += " \\\\\n\\hline\n";
  for (PathType p : kPathTypes) {
    out += fmt::format("\\multicolumn{{9}}{{|l|}}{{\\textbf{{{}}}}} \\\\\n\\hline\n",
                       kBlockTitles[static_cast<int>(p)]);
    for (const TableRow& row : rows) {
      if (blockEmpty(row, p)) continue;
      out += latexEscape(row.agent);
      for (Column c : kColumns) {
        const Cell& cell = row.at(p, c);
        out += fmt::format(" & {} & {}", formatPercent(cell.success), formatPercent(cell.spl));
      }
      out += " \\\\\n";
    }
    out += "\\hline\n";
  }
  out += "\\end{tabular}\n";
  return out;
}

}  // namespace

std::string_view tableFormatName(TableFormat f) { return kFormatNames[static_cast<int>(f)]; }

TableFormat parseTableFormat(std::string_view name) {
  for (int i = 0; i < 3; ++i) {
    if (kFormatNames[i] == name) return static_cast<TableFormat>(i);
  }
  fail("unknown table format '{}' (expected md, csv or latex)", name);
}

std::string formatPercent(double percent) {
  if (std::isnan(percent)) return "-";
  // Round half away from zero on the decimal value; the 1e-9 guard keeps
  // binary noise (12.25 stored as 12.2499999...) from rounding down.
  const double tenths = std::round(percent * 10.0 + (percent >= 0 ? 1e-9 : -1e-9));
  return fmt::format("{:.1f}", tenths == 0.0 ? 0.0 : tenths / 10.0);  // no "-0.0"
}

std::string formatTable(const std::vector<TableRow>& rows, TableFormat format) {
  switch (format) {
    case TableFormat::Markdown: return markdown(rows);
    case TableFormat::Csv: return csv(rows);
    case TableFormat::Latex: return latex(rows);
  }
  NAVBENCH_ASSERT(false);
  return {};
}

}  // namespace navbench::metrics
