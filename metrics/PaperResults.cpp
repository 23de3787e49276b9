#include "metrics/PaperResults.h"

#include "core/Error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace navbench::metrics {

namespace detail {
extern const std::string_view kPaperResultsCsv;
}

namespace {

// Splits one CSV line; fields may be double-quoted ("" for a quote).
std::vector<std::string> splitCsv(std::string_view line, std::string_view source, int line_number) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  if (quoted) fail("{}:{}: unterminated quote", source, line_number);
  return fields;
}

double parsePercent(const std::string& text, const char* what, std::string_view source,
                    int line_number) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(value) || value < 0.0 ||
      value > 100.0) {
    fail("{}:{}: {} '{}' is not a percentage in [0, 100]", source, line_number, what, text);
  }
  return value;
}

}  // namespace

std::string_view paperResultsCsv() { return detail::kPaperResultsCsv; }

std::vector<PaperResult> parsePaperResults(std::string_view csv, std::string_view source) {
  std::vector<PaperResult> results;
  bool header_seen = false;
  int line_number = 0;
  std::size_t pos = 0;
  while (pos <= csv.size()) {
    const std::size_t newline = csv.find('\n', pos);
    const std::string_view line =
        csv.substr(pos, newline == std::string_view::npos ? std::string_view::npos : newline - pos);
    pos = newline == std::string_view::npos ? csv.size() + 1 : newline + 1;
    ++line_number;
    if (line.empty() || line == "\r" || line.front() == '#') continue;
    const auto fields = splitCsv(line, source, line_number);
    if (!header_seen) {
      const std::vector<std::string> expected{"table", "agent", "path_type", "difficulty", "success", "spl"};
      if (fields != expected) {
        fail("{}:{}: header must be table,agent,path_type,difficulty,success,spl", source, line_number);
      }
      header_seen = true;
      continue;
    }
    if (fields.size() != 6) {
      fail("{}:{}: expected 6 fields, got {}", source, line_number, fields.size());
    }
    PaperResult r;
    if (fields[0] == "1") {
      r.table = 1;
    } else if (fields[0] == "2") {
      r.table = 2;
    } else {
      fail("{}:{}: table '{}' must be 1 or 2", source, line_number, fields[0]);
    }
    r.agent = fields[1];
    if (r.agent.empty()) fail("{}:{}: empty agent name", source, line_number);
    try {
      r.path_type = parsePathType(fields[2]);
      r.column = parseColumn(fields[3]);
    } catch (const Error& e) {
      fail("{}:{}: {}", source, line_number, e.what());
    }
    r.success = parsePercent(fields[4], "success", source, line_number);
    r.spl = parsePercent(fields[5], "spl", source, line_number);
    results.push_back(std::move(r));
  }
  if (!header_seen) fail("{}: no header line", source);
  return results;
}

const std::vector<PaperResult>& paperResults() {
  static const std::vector<PaperResult> results =
      parsePaperResults(paperResultsCsv(), "metrics/data/paper_results.csv (embedded)");
  return results;
}

std::vector<TableRow> paperTableRows(int table, std::string_view suffix) {
  std::vector<TableRow> rows;
  for (const PaperResult& r : paperResults()) {
    if (r.table != table) continue;
    const std::string name = r.agent + std::string(suffix);
    auto it = std::find_if(rows.begin(), rows.end(),
                           [&](const TableRow& row) { return row.agent == name; });
    if (it == rows.end()) {
      rows.emplace_back();
      rows.back().agent = name;
      it = rows.end() - 1;
    }
    Cell& cell = it->at(r.path_type, r.column);
    cell.episodes = kUnknownEpisodes;
    cell.success = r.success;
    cell.spl = r.spl;
  }
  return rows;
}

Ablation parseAblationName(std::string_view name) {
  constexpr std::string_view kMpm = "FeudalNav ablation: MPM=", kWayNet = " WayNet=", kLlw = " LLW=";
  const std::size_t waynet = name.find(kWayNet);
  const std::size_t llw = name.find(kLlw);
  if (name.substr(0, kMpm.size()) != kMpm || waynet == std::string_view::npos ||
      llw == std::string_view::npos || waynet < kMpm.size() || llw < waynet + kWayNet.size()) {
    fail("'{}' is not a Table 2 row name (\"FeudalNav ablation: MPM=.. WayNet=.. LLW=..\")", name);
  }
  Ablation a;
  a.mpm = name.substr(kMpm.size(), waynet - kMpm.size());
  a.waynet = name.substr(waynet + kWayNet.size(), llw - waynet - kWayNet.size());
  a.llw = name.substr(llw + kLlw.size());
  if (a.mpm.empty() || a.waynet.empty() || a.llw.empty()) {
    fail("Table 2 row name '{}' has an empty MPM, WayNet or LLW", name);
  }
  return a;
}

std::vector<AblationRow> paperAblationRows(std::string_view agent) {
  std::vector<AblationRow> rows;
  for (TableRow& row : paperTableRows(2, "")) {
    AblationRow r{parseAblationName(row.agent), std::move(row)};
    r.row.agent = std::string(agent);
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace navbench::metrics
