// `navbench table RUN_DIR... [--format md|csv|latex] [--with-paper] [--with-ablation] [--json]`:
// the paper's Table 1 layout from the episode records of one or more runs.
#include "apps/Commands.h"
#include "metrics/Aggregate.h"
#include "metrics/PaperResults.h"
#include "metrics/RunLog.h"
#include "metrics/Summary.h"
#include "metrics/Table.h"
#include "core/Error.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace navbench::app {

namespace {

struct TableOptions {
  std::vector<std::string> run_dirs;
  std::string format = "md";
  bool with_paper = false;
  bool with_ablation = false;
  bool json = false;
};

std::vector<metrics::TableRow> rowsOfRuns(const std::vector<std::string>& run_dirs) {
  std::vector<metrics::TableRow> rows;
  std::vector<std::string> row_dirs;  // run dir of each row, to label clashes
  for (const std::string& dir : run_dirs) {
    const metrics::RunLogContents log = metrics::readRunDir(dir);
    if (log.truncated_tail) {
      std::fprintf(stderr, "navbench: warning: %s; that episode is not counted (resume the run to redo it)\n",
                   log.truncated_tail->c_str());
    }
    if (log.duplicates > 0) {
      std::fprintf(stderr, "navbench: warning: %s: %zu duplicate records ignored (the first of each is kept)\n",
                   log.file.string().c_str(), log.duplicates);
    }
    if (log.records.empty()) fail("'{}' holds no episode records", log.file.string());
    for (metrics::TableRow& row : metrics::aggregate(log.records)) {
      int invalid = 0;
      for (auto p : kPathTypes) {
        for (auto d : kDifficulties) invalid += row.at(p, metrics::columnOf(d)).invalid;
      }
      if (invalid > 0) {
        std::fprintf(stderr, "navbench: warning: %s: agent '%s': %d invalid episodes left out of the means\n",
                     log.file.string().c_str(), row.agent.c_str(), invalid);
      }
      rows.push_back(std::move(row));
      row_dirs.push_back(dir);
    }
  }
  // Two runs of the same agent: label both rows with their run directory.
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string name = rows[i].agent;
    const auto clashes = std::count_if(rows.begin(), rows.end(),
                                       [&](const metrics::TableRow& r) { return r.agent == name; });
    if (clashes < 2) continue;
    for (std::size_t k = i; k < rows.size(); ++k) {
      if (rows[k].agent == name) rows[k].agent = name + " (" + row_dirs[k] + ")";
    }
  }
  return rows;
}

void runTable(const TableOptions& options) {
  const metrics::TableFormat format = metrics::parseTableFormat(options.format);
  std::vector<metrics::TableRow> rows = rowsOfRuns(options.run_dirs);
  if (options.with_paper) {
    for (auto& row : metrics::paperTableRows(1)) rows.push_back(std::move(row));
  }
  if (options.with_ablation) {
    for (auto& row : metrics::paperTableRows(2)) rows.push_back(std::move(row));
  }
  const std::string text = options.json ? metrics::tableJson(rows) : metrics::formatTable(rows, format);
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

}  // namespace

void registerTableCommand(CLI::App& app) {
  auto options = std::make_shared<TableOptions>();
  CLI::App* cmd = app.add_subcommand(
      "table", "print the paper's Table 1 layout (Succ/SPL %) from run directories' episodes.jsonl");
  cmd->add_option("run_dirs", options->run_dirs, "run directories (each holds episodes.jsonl)")
      ->required();
  cmd->add_option("--format", options->format, "md, csv (tidy) or latex")
      ->check(CLI::IsMember({"md", "csv", "latex"}));
  cmd->add_flag("--with-paper", options->with_paper,
                "add the paper's published Table 1 rows, marked (paper)");
  cmd->add_flag("--with-ablation", options->with_ablation,
                "add the paper's Table 2 (FeudalNav ablation) rows, marked (paper)");
  cmd->add_flag("--json", options->json, "print the cells as JSON (unrounded percentages)");
  cmd->callback([options] { runTable(*options); });
}

}  // namespace navbench::app
