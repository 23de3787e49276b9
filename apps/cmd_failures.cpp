// `navbench failures RUN_DIR... [--json]`: where each agent's episodes
// failed (metrics/Failures.h), per split and on average.
#include "apps/Commands.h"
#include "apps/RunLabels.h"
#include "core/Error.h"
#include "metrics/Failures.h"
#include "metrics/RunLog.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace navbench::app {

namespace {

struct FailuresOptions {
  std::vector<std::string> run_dirs;
  bool json = false;
};

void runFailures(const FailuresOptions& o) {
  std::vector<metrics::FailureBreakdown> all;
  std::vector<std::string> dirs;
  for (const std::string& dir : o.run_dirs) {
    const metrics::RunLogContents log = metrics::readRunDir(dir);
    if (log.records.empty()) fail("'{}' holds no episode records", log.file.string());
    std::vector<metrics::FailureBreakdown> runs;
    try {
      runs = metrics::failureBreakdowns(log.records);
    } catch (const Error& e) {
      fail("{}: {}", log.file.string(), e.what());
    }
    for (metrics::FailureBreakdown& b : runs) {
      all.push_back(std::move(b));
      dirs.push_back(dir);
    }
  }
  // The same agent in two runs is told apart by the run directory's name.
  std::vector<std::string> agents;
  for (const metrics::FailureBreakdown& b : all) agents.push_back(b.agent);
  const std::vector<std::string> labels = runLabels(agents, dirs, [](std::size_t, std::size_t) { return true; });
  for (size_t i = 0; i < all.size(); ++i) all[i].agent = labels[i];
  const std::string text = o.json ? metrics::failureTableJson(all) : metrics::failureTableText(all);
  std::fwrite(text.data(), 1, text.size(), stdout);
}

}  // namespace

void registerFailuresCommand(CLI::App& app) {
  auto o = std::make_shared<FailuresOptions>();
  CLI::App* cmd = app.add_subcommand(
      "failures",
      "where episodes failed, per agent and split: success, stopped away, recognition miss (within 1 m facing the "
      "goal, no stop), near but not facing, exploration miss (never within 1 m), error");
  cmd->add_option("run_dirs", o->run_dirs, "run directories (each holds episodes.jsonl)")->required();
  cmd->add_flag("--json", o->json, "print the fractions as JSON (in [0, 1])");
  cmd->callback([o] { runFailures(*o); });
}

}  // namespace navbench::app
