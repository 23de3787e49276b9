#include "metrics/Aggregate.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace navbench::metrics {

namespace {
constexpr std::string_view kColumnNames[] = {"easy", "medium", "hard", "average"};
}  // namespace

std::string_view columnName(Column c) { return kColumnNames[static_cast<int>(c)]; }

Column parseColumn(std::string_view name) {
  for (Column c : kColumns) {
    if (columnName(c) == name) return c;
  }
  fail("unknown difficulty column '{}' (expected one of: easy, medium, hard, average)", name);
}

void fillAverages(TableRow& row) {
  for (PathType p : kPathTypes) {
    Cell average;
    int filled = 0;
    double success_sum = 0.0, spl_sum = 0.0;
    bool unknown_count = false;
    for (Difficulty d : kDifficulties) {
      const Cell& cell = row.at(p, columnOf(d));
      average.invalid += cell.invalid;
      if (cell.episodes == kUnknownEpisodes) unknown_count = true;
      if (cell.empty() || std::isnan(cell.success)) continue;
      ++filled;
      if (cell.episodes > 0) average.episodes += cell.episodes;
      success_sum += cell.success;
      spl_sum += cell.spl;
    }
    if (filled == 3) {
      average.success = success_sum / filled;
      average.spl = spl_sum / filled;
      if (unknown_count) average.episodes = kUnknownEpisodes;
    }
    row.at(p, Column::Average) = average;
  }
}

std::vector<TableRow> aggregate(const std::vector<EpisodeResult>& records) {
  // Sort indices by key so floating-point sums are order-independent.
  std::vector<const EpisodeResult*> sorted;
  sorted.reserve(records.size());
  for (const auto& r : records) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const EpisodeResult* a, const EpisodeResult* b) { return a->key() < b->key(); });

  std::vector<std::string> agent_order;
  for (const auto& r : records) {
    if (std::find(agent_order.begin(), agent_order.end(), r.agent) == agent_order.end()) {
      agent_order.push_back(r.agent);
    }
  }
  struct Sums {
    int episodes = 0, invalid = 0, successes = 0;
    double spl = 0.0;
  };
  std::map<std::string, std::array<std::array<Sums, 3>, 2>> sums;
  for (const EpisodeResult* r : sorted) {
    Sums& s = sums[r->agent][static_cast<int>(r->path_type)][static_cast<int>(r->difficulty)];
    if (!r->countsInMetrics()) {
      ++s.invalid;
      continue;
    }
    ++s.episodes;
    s.successes += r->success ? 1 : 0;
    s.spl += r->spl;
  }

  std::vector<TableRow> rows;
  for (const auto& agent : agent_order) {
    TableRow row;
    row.agent = agent;
    const auto& agent_sums = sums[agent];
    for (PathType p : kPathTypes) {
      for (Difficulty d : kDifficulties) {
        const Sums& s = agent_sums[static_cast<int>(p)][static_cast<int>(d)];
        Cell& cell = row.at(p, columnOf(d));
        cell.episodes = s.episodes;
        cell.invalid = s.invalid;
        if (s.episodes > 0) {
          cell.success = 100.0 * s.successes / s.episodes;
          cell.spl = 100.0 * s.spl / s.episodes;
        }
      }
    }
    fillAverages(row);
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace navbench::metrics
