#include "metrics/Table.h"

#include "core/Error.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

namespace navbench::metrics {

namespace {

constexpr std::string_view kFormatNames[] = {"md", "csv", "latex", "html"};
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

// Table 2's module columns of a row, in print order.
std::array<const std::string*, 3> moduleLabels(const Ablation& a) { return {&a.mpm, &a.waynet, &a.llw}; }
constexpr const char* kModuleTitles[] = {"MPM", "WayNet", "LLW"};

// Both layouts: `modules` adds Table 2's three columns before the agent.
std::string markdown(const std::vector<AblationRow>& rows, bool modules) {
  std::string out = "| Path |";
  if (modules) {
    for (const char* title : kModuleTitles) out += fmt::format(" {} |", title);
  }
  out += " Agent |";
  for (const char* title : kColumnTitles) out += fmt::format(" {0} Succ | {0} SPL |", title);
  out += modules ? "\n|---|---|---|---|---|" : "\n|---|---|";
  for (int i = 0; i < 4; ++i) out += "---:|---:|";
  out += "\n";
  for (PathType p : kPathTypes) {
    for (const AblationRow& r : rows) {
      if (blockEmpty(r.row, p)) continue;
      out += fmt::format("| {} |", kBlockTitles[static_cast<int>(p)]);
      if (modules) {
        for (const std::string* label : moduleLabels(r.ablation)) {
          out += fmt::format(" {} |", markdownEscape(*label));
        }
      }
      out += fmt::format(" {} |", markdownEscape(r.row.agent));
      for (Column c : kColumns) {
        const Cell& cell = r.row.at(p, c);
        out += fmt::format(" {} | {} |", formatPercent(cell.success), formatPercent(cell.spl));
      }
      out += "\n";
    }
  }
  return out;
}

std::string csv(const std::vector<AblationRow>& rows, bool modules) {
  std::string out = modules ? "mpm,waynet,llw," : "";
  out += "agent,path_type,difficulty,episodes,success,spl\n";
  for (const AblationRow& r : rows) {
    std::string lead;
    if (modules) {
      for (const std::string* label : moduleLabels(r.ablation)) lead += csvField(*label) + ",";
    }
    lead += csvField(r.row.agent);
    for (PathType p : kPathTypes) {
      for (Column c : kColumns) {
        const Cell& cell = r.row.at(p, c);
        if (cell.empty() || std::isnan(cell.success)) continue;
        const std::string episodes =
            cell.episodes == kUnknownEpisodes ? std::string() : std::to_string(cell.episodes);
        out += fmt::format("{},{},{},{},{},{}\n", lead, pathTypeName(p), columnName(c), episodes,
                           formatPercent(cell.success), formatPercent(cell.spl));
      }
    }
  }
  return out;
}

std::string latex(const std::vector<AblationRow>& rows, bool modules) {
  std::string out = modules ? "\\begin{tabular}{|c|c|c|l|cc|cc|cc||cc|}\n\\hline\n"
                            : "\\begin{tabular}{|l|cc|cc|cc||cc|}\n\\hline\n";
  out += modules ? "MPM & WayNet & LLW & Agent" : "Agent";
  for (int i = 0; i < 4; ++i) {
    out += fmt::format(" & \\multicolumn{{2}}{{c{}|}}{{{}}}", i == 2 ? "|" : "", kColumnTitles[i]);
  }
  out += " \\\\\n";
  if (modules) out += " & & &";
  for (int i = 0; i < 4; ++i) out += " & Succ$\\uparrow$ & SPL$\\uparrow$";
  out += " \\\\\n\\hline\n";
  const int width = modules ? 12 : 9;
  for (PathType p : kPathTypes) {
    out += fmt::format("\\multicolumn{{{}}}{{|l|}}{{\\textbf{{{}}}}} \\\\\n\\hline\n", width,
                       kBlockTitles[static_cast<int>(p)]);
    for (const AblationRow& r : rows) {
      if (blockEmpty(r.row, p)) continue;
      if (modules) {
        for (const std::string* label : moduleLabels(r.ablation)) out += latexEscape(*label) + " & ";
      }
      out += latexEscape(r.row.agent);
      for (Column c : kColumns) {
        const Cell& cell = r.row.at(p, c);
        out += fmt::format(" & {} & {}", formatPercent(cell.success), formatPercent(cell.spl));
      }
      out += " \\\\\n";
    }
    out += "\\hline\n";
  }
  out += "\\end{tabular}\n";
  return out;
}

std::string html(const std::vector<AblationRow>& rows, bool modules) {
  std::string out = "<table class=\"results\">\n<thead><tr>";
  if (modules) {
    for (const char* title : kModuleTitles) out += fmt::format("<th rowspan=\"2\">{}</th>", title);
  }
  out += "<th rowspan=\"2\">Agent</th>";
  for (const char* title : kColumnTitles) out += fmt::format("<th colspan=\"2\">{}</th>", title);
  out += "</tr>\n<tr>";
  for (int i = 0; i < 4; ++i) out += "<th>Succ&uarr;</th><th>SPL&uarr;</th>";
  out += "</tr></thead>\n<tbody>\n";
  const int width = modules ? 12 : 9;
  for (PathType p : kPathTypes) {
    out += fmt::format("<tr class=\"block\"><th colspan=\"{}\">{}</th></tr>\n", width, kBlockTitles[static_cast<int>(p)]);
    for (const AblationRow& r : rows) {
      if (blockEmpty(r.row, p)) continue;
      const bool paper = r.row.at(p, Column::Average).episodes == kUnknownEpisodes ||
                         r.row.at(p, Column::Easy).episodes == kUnknownEpisodes;
      out += paper ? "<tr class=\"paper\">" : "<tr>";
      if (modules) {
        for (const std::string* label : moduleLabels(r.ablation)) out += "<td>" + htmlEscape(*label) + "</td>";
      }
      const std::string agent = htmlEscape(r.row.agent);
      out += "<td class=\"agent\">" + agent + "</td>";
      for (Column c : kColumns) {
        const Cell& cell = r.row.at(p, c);
        for (const char* metric : {"succ", "spl"}) {
          out += fmt::format("<td data-agent=\"{}\" data-path=\"{}\" data-column=\"{}\" data-metric=\"{}\">{}</td>", agent,
                             pathTypeName(p), columnName(c), metric,
                             formatPercent(metric[1] == 'u' ? cell.success : cell.spl));
        }
      }
      out += "</tr>\n";
    }
  }
  out += "</tbody>\n</table>\n";
  return out;
}

std::string render(const std::vector<AblationRow>& rows, TableFormat format, bool modules) {
  switch (format) {
    case TableFormat::Markdown: return markdown(rows, modules);
    case TableFormat::Csv: return csv(rows, modules);
    case TableFormat::Latex: return latex(rows, modules);
    case TableFormat::Html: return html(rows, modules);
  }
  NAVBENCH_ASSERT(false);
  return {};
}

}  // namespace

std::string_view tableFormatName(TableFormat f) { return kFormatNames[static_cast<int>(f)]; }

TableFormat parseTableFormat(std::string_view name) {
  for (int i = 0; i < 4; ++i) {
    if (kFormatNames[i] == name) return static_cast<TableFormat>(i);
  }
  fail("unknown table format '{}' (expected md, csv, latex or html)", name);
}

std::string htmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string formatPercent(double percent) {
  if (std::isnan(percent)) return "-";
  // Round half away from zero on the decimal value; the 1e-9 guard keeps
  // binary noise (12.25 stored as 12.2499999...) from rounding down.
  const double tenths = std::round(percent * 10.0 + (percent >= 0 ? 1e-9 : -1e-9));
  return fmt::format("{:.1f}", tenths == 0.0 ? 0.0 : tenths / 10.0);  // no "-0.0"
}

std::string formatTable(const std::vector<TableRow>& rows, TableFormat format) {
  std::vector<AblationRow> plain;
  plain.reserve(rows.size());
  for (const TableRow& row : rows) plain.push_back({Ablation{}, row});
  return render(plain, format, false);
}

std::string formatAblationTable(const std::vector<AblationRow>& rows, TableFormat format) {
  return render(rows, format, true);
}

Ablation ablationOfColumns(const std::map<std::string, std::string>& columns) {
  Ablation a;
  const auto label = [&](const char* key) {
    const auto it = columns.find(key);
    return it == columns.end() ? std::string("-") : it->second;
  };
  a.mpm = label("mpm");
  a.waynet = label("waynet");
  a.llw = label("llw");
  return a;
}

}  // namespace navbench::metrics
