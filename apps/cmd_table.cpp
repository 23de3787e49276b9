// `navbench table RUN_DIR... [--table 1|2] [--format md|csv|latex|html] [--with-paper] [--with-ablation] [--json]`:
// the paper's Table 1 layout (or Table 2's, the FeudalNav ablation, with its
// MPM / WayNet / LLW columns) from the episode records of one or more runs.
#include "apps/Commands.h"
#include "apps/RunLabels.h"
#include "eval/RunDirectory.h"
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
  int table = 1;
  std::string format = "md";
  bool with_paper = false;
  bool with_ablation = false;
  bool json = false;
};

/// The rows of the runs and the run directory of each.
struct RunRows {
  std::vector<metrics::TableRow> rows;
  std::vector<std::string> dirs;
};

RunRows rowsOfRuns(const std::vector<std::string>& run_dirs) {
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
    eval::RunConfig config;  // none: an unmarked row
    if (std::filesystem::exists(std::filesystem::path(dir) / eval::kRunConfigFileName)) config = eval::readRunConfig(dir);
    for (metrics::TableRow& row : metrics::aggregate(log.records)) {
      row.agent = eval::rowLabel(row.agent, config);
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
  return {std::move(rows), std::move(row_dirs)};
}

/// Rows of one agent that `same` cannot tell apart are labelled with their
/// run directory's name (RunLabels.h).
template <class Same>
void labelClashes(std::vector<metrics::TableRow*> rows, const std::vector<std::string>& dirs, Same same) {
  std::vector<std::string> agents;
  for (const metrics::TableRow* r : rows) agents.push_back(r->agent);
  const std::vector<std::string> labels = runLabels(agents, dirs, same);
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i]->agent = labels[i];
}

std::vector<metrics::TableRow*> pointers(std::vector<metrics::TableRow>& rows) {
  std::vector<metrics::TableRow*> out;
  for (metrics::TableRow& r : rows) out.push_back(&r);
  return out;
}

/// Table 2: each run's modules from its config.yaml, measured rows in the
/// paper's order of the module triples (triples it does not have last), then
/// the published rows.
void printAblationTable(const TableOptions& options) {
  if (options.with_ablation) {
    fail("--with-ablation adds Table 2's published rows to Table 1; with --table 2 use --with-paper");
  }
  const metrics::TableFormat format = metrics::parseTableFormat(options.format);
  RunRows runs = rowsOfRuns(options.run_dirs);
  std::vector<metrics::AblationRow> rows;
  for (std::size_t i = 0; i < runs.rows.size(); ++i) {
    const eval::RunConfig config = eval::readRunConfig(runs.dirs[i]);
    const std::string source = (std::filesystem::path(runs.dirs[i]) / eval::kRunConfigFileName).string();
    rows.push_back({metrics::ablationOfColumns(config.table_columns), std::move(runs.rows[i])});
  }
  // Table 2's module columns tell most of its rows apart.
  std::vector<metrics::TableRow*> measured;
  for (metrics::AblationRow& r : rows) measured.push_back(&r.row);
  labelClashes(measured, runs.dirs, [&](std::size_t i, std::size_t k) { return rows[i].ablation == rows[k].ablation; });
  const std::vector<metrics::AblationRow> paper = metrics::paperAblationRows();
  const auto rank = [&](const metrics::AblationRow& r) {
    const auto it = std::find_if(paper.begin(), paper.end(),
                                 [&](const metrics::AblationRow& p) { return p.ablation == r.ablation; });
    return it - paper.begin();
  };
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  if (options.with_paper) rows.insert(rows.end(), paper.begin(), paper.end());
  const std::string text =
      options.json ? metrics::ablationTableJson(rows) : metrics::formatAblationTable(rows, format);
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

void runTable(const TableOptions& options) {
  if (options.table == 2) return printAblationTable(options);
  const metrics::TableFormat format = metrics::parseTableFormat(options.format);
  RunRows runs = rowsOfRuns(options.run_dirs);
  std::vector<metrics::TableRow> rows = std::move(runs.rows);
  labelClashes(pointers(rows), runs.dirs, [](std::size_t, std::size_t) { return true; });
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
      "table", "print the paper's Table 1 or Table 2 layout (Succ/SPL %) from run directories' episodes.jsonl");
  cmd->add_option("run_dirs", options->run_dirs, "run directories (each holds episodes.jsonl)")
      ->required();
  cmd->add_option("--table", options->table,
                  "1: the main comparison; 2: the FeudalNav ablation, with MPM, WayNet and LLW columns "
                  "read from each run's config.yaml")
      ->check(CLI::IsMember({1, 2}))
      ->capture_default_str();
  cmd->add_option("--format", options->format, "md, csv (tidy), latex or html (a <table>)")
      ->check(CLI::IsMember({"md", "csv", "latex", "html"}));
  cmd->add_flag("--with-paper", options->with_paper,
                "add the paper's published rows of the chosen table, marked (paper)");
  cmd->add_flag("--with-ablation", options->with_ablation,
                "with --table 1: add the paper's Table 2 (FeudalNav ablation) rows, marked (paper)");
  cmd->add_flag("--json", options->json, "print the cells as JSON (unrounded percentages)");
  cmd->callback([options] { runTable(*options); });
}

}  // namespace navbench::app
