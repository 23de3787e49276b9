// Run directories being resumed: a finished quick run (tests/data/fuzz/run_dir)
// with one of its files replaced by the input, taken through what
// `eval --resume` does before and after running episodes: the config check,
// the rank logs' merge, the log opened for appending (a torn last line cut),
// the provenance appended to, the records read, summarised and tabled.
// Input: one byte (which file, modulo kFiles), then the file.
#include "eval/EvalRun.h"
#include "eval/RunDirectory.h"
#include "fuzz/FuzzSupport.h"
#include "metrics/Aggregate.h"
#include "metrics/RunLog.h"
#include "metrics/Summary.h"

#include <iterator>

namespace {

namespace fs = std::filesystem;
using namespace navbench;

constexpr const char* kFiles[] = {"episodes.jsonl", "ranks/rank-1.jsonl", "config.yaml", "provenance.json"};
constexpr size_t kFileCount = sizeof(kFiles) / sizeof(kFiles[0]);

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const fs::path kTemplate = NAVBENCH_FUZZ_DATA "/run_dir";
  static const std::string kConfig = readText(kTemplate / "config.yaml");
  const fs::path run = fuzz::scratchDir() / "run";
  fs::remove_all(run);
  fs::create_directories(run);
  for (const char* name : {"config.yaml", "provenance.json", "episodes.jsonl"}) fs::copy_file(kTemplate / name, run / name);
  fuzz::writeBytes(run / kFiles[data[0] % kFileCount], data + 1, size - 1);
  fuzz::refuseOnlyWithNavbenchError([&] {
    const eval::RunDirectory dir(run, kConfig, /*resume=*/true);
    eval::mergeRankLogs(run, /*fsync_each=*/false);
    metrics::RunLog::Options options;
    options.fsync_each = false;
    {
      metrics::RunLog log(run, metrics::RunLog::Mode::Resume, options);
      eval::SessionProvenance session;
      session.agent = "random";
      session.episodes_already_done = log.existing().records.size();
      dir.writeProvenance(session);
    }
    dir.updateProvenance(eval::EvalStats{});
    const metrics::RunLogContents contents = metrics::readRunDir(run);
    metrics::writeSummary(run, contents.records);
    eval::writeTables(run, metrics::aggregate(contents.records));
  });
  return 0;
}
