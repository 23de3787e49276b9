#include "agents/ddppo/train/LearningCurve.h"

#include "core/AtomicFile.h"
#include "core/Error.h"

#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace navbench::ddppo {

namespace {
const char* kHeader = "steps,train_hours,val_success,val_spl,val_episodes,train_success,train_return";
}  // namespace

std::vector<CurveRow> readCurve(const std::filesystem::path& path) {
  std::vector<CurveRow> rows;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return rows;
  if (line != kHeader) fail("'{}': not a DD-PPO curve (header '{}')", path.string(), line);
  while (std::getline(in, line)) {
    CurveRow r;
    if (std::sscanf(line.c_str(), "%lld,%lf,%lf,%lf,%zu,%lf,%lf", &r.steps, &r.hours, &r.success, &r.spl, &r.episodes,
                    &r.train_success, &r.train_return) != 7)
      fail("'{}': malformed row '{}'", path.string(), line);
    rows.push_back(r);
  }
  return rows;
}

void writeCurve(const std::filesystem::path& path, const std::vector<CurveRow>& rows) {
  std::string text = std::string(kHeader) + "\n";
  for (const CurveRow& r : rows)
    text += fmt::format("{},{:.4f},{:.4f},{:.4f},{},{:.4f},{:.4f}\n", r.steps, r.hours, r.success, r.spl, r.episodes,
                        r.train_success, r.train_return);
  writeFileAtomic(path.string(), text);
}

}  // namespace navbench::ddppo
