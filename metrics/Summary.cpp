#include "metrics/Summary.h"

#include "core/Error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

namespace navbench::metrics {

namespace fs = std::filesystem;

namespace {

nlohmann::ordered_json numberOrNull(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

nlohmann::ordered_json cellJson(const Cell& cell) {
  nlohmann::ordered_json j;
  j["episodes"] = cell.episodes == kUnknownEpisodes ? nlohmann::ordered_json(nullptr)
                                                    : nlohmann::ordered_json(cell.episodes);
  j["invalid"] = cell.invalid;
  j["success"] = numberOrNull(cell.success);
  j["spl"] = numberOrNull(cell.spl);
  return j;
}

nlohmann::ordered_json rowJson(const TableRow& row) {
  nlohmann::ordered_json j;
  j["agent"] = row.agent;
  for (PathType p : kPathTypes) {
    nlohmann::ordered_json block;
    for (Column c : kColumns) block[std::string(columnName(c))] = cellJson(row.at(p, c));
    j[std::string(pathTypeName(p))] = block;
  }
  return j;
}

std::string document(const nlohmann::ordered_json& j) { return j.dump(2) + "\n"; }

}  // namespace

std::string tableJson(const std::vector<TableRow>& rows) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const TableRow& row : rows) j.push_back(rowJson(row));
  return document(j);
}

std::string ablationTableJson(const std::vector<AblationRow>& rows) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const AblationRow& r : rows) {
    nlohmann::ordered_json row;
    row["mpm"] = r.ablation.mpm;
    row["waynet"] = r.ablation.waynet;
    row["llw"] = r.ablation.llw;
    row.update(rowJson(r.row));
    j.push_back(std::move(row));
  }
  return document(j);
}

std::string summaryJson(const std::vector<EpisodeResult>& records) {
  const std::vector<TableRow> rows = aggregate(records);
  nlohmann::ordered_json j;
  j["records"] = records.size();
  j["agents"] = nlohmann::ordered_json::array();
  for (const TableRow& row : rows) {
    std::vector<const EpisodeResult*> mine;
    for (const auto& r : records) {
      if (r.agent == row.agent) mine.push_back(&r);
    }
    // Sum in key order so the summary does not depend on record order.
    std::sort(mine.begin(), mine.end(),
              [](const EpisodeResult* a, const EpisodeResult* b) { return a->key() < b->key(); });
    std::map<Termination, int> terminations;
    int counted = 0, invalid = 0;
    double steps = 0, collisions = 0, path = 0, distance = 0, wall = 0;
    int distance_count = 0;
    for (const EpisodeResult* r : mine) {
      ++terminations[r->termination];
      if (std::isfinite(r->wall_seconds)) wall += r->wall_seconds;
      if (!r->countsInMetrics()) {
        ++invalid;
        continue;
      }
      ++counted;
      steps += r->steps;
      collisions += r->collisions;
      path += r->path_length;
      if (std::isfinite(r->final_distance_to_goal)) {
        distance += r->final_distance_to_goal;
        ++distance_count;
      }
    }
    nlohmann::ordered_json a;
    a["agent"] = row.agent;
    a["episodes"] = counted;
    a["invalid"] = invalid;
    nlohmann::ordered_json t;
    for (Termination term : {Termination::Success, Termination::StoppedFar, Termination::Timeout,
                             Termination::AgentError, Termination::InvalidEpisode}) {
      t[std::string(terminationName(term))] = terminations[term];
    }
    a["terminations"] = t;
    const double nan = std::nan("");
    a["mean_steps"] = numberOrNull(counted ? steps / counted : nan);
    a["mean_collisions"] = numberOrNull(counted ? collisions / counted : nan);
    a["mean_path_length"] = numberOrNull(counted ? path / counted : nan);
    a["mean_final_distance_to_goal"] = numberOrNull(distance_count ? distance / distance_count : nan);
    a["total_wall_seconds"] = wall;
    a["table"] = rowJson(row);
    j["agents"].push_back(a);
  }
  return document(j);
}

void writeSummary(const fs::path& run_dir, const std::vector<EpisodeResult>& records) {
  const fs::path file = run_dir / kSummaryFileName;
  const fs::path temp = run_dir / (std::string(kSummaryFileName) + ".tmp");
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot write '{}'", temp.string());
    out << summaryJson(records);
    if (!out) fail("cannot write '{}'", temp.string());
  }
  std::error_code ec;
  fs::rename(temp, file, ec);
  if (ec) fail("cannot rename '{}' to '{}': {}", temp.string(), file.string(), ec.message());
}

}  // namespace navbench::metrics
