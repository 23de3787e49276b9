// `navbench report RUN_DIR... --out DIR [--title TEXT]`: a self-contained
// HTML report of runs, DIR/index.html (eval/HtmlReport.h).
#include "apps/Commands.h"

#include "core/AtomicFile.h"
#include "eval/HtmlReport.h"
#include "eval/RunDirectory.h"
#include "core/Error.h"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace navbench::app {

namespace {

struct ReportOptions {
  std::vector<std::string> run_dirs;
  std::string out;
  std::string title = "navbench report";
};

void runReport(const ReportOptions& o) {
  eval::ReportRequest request;
  request.run_dirs = o.run_dirs;
  request.title = o.title;
  const std::string html = eval::htmlReport(request);
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) fail("cannot create '{}': {}", o.out, ec.message());
  const std::filesystem::path file = std::filesystem::path(o.out) / "index.html";
  writeFileAtomic(file, html);
  std::printf("wrote %s (%zu KB, %zu runs)\n", file.string().c_str(), html.size() / 1024, o.run_dirs.size());
}

}  // namespace

void registerReportCommand(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report", "a self-contained HTML report of run directories: charts, tables, histograms, episodes, provenance");
  cmd->add_option("run_dirs", o->run_dirs, "run directories (each holds episodes.jsonl)")->required();
  cmd->add_option("--out", o->out, "directory for index.html")->required();
  cmd->add_option("--title", o->title, "the page's title")->capture_default_str();
  cmd->callback([o] { runReport(*o); });
}

}  // namespace navbench::app
