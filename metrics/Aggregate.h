#pragma once
// Aggregation of episode records into the cells of the paper's Table 1:
// per agent x path type x difficulty, the episode count, success rate and SPL
// in percent; the Average column is the unweighted mean of the three
// difficulty cells (as the paper averages easy, medium and hard), not a
// pooled mean over episodes.
#include "metrics/EpisodeResult.h"

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace navbench::metrics {

/// Column of a table block: the three difficulties, then their average.
enum class Column { Easy, Medium, Hard, Average };
inline constexpr Column kColumns[] = {Column::Easy, Column::Medium, Column::Hard, Column::Average};

/// "easy", "medium", "hard", "average".
std::string_view columnName(Column column);
/// Inverse of columnName; throws navbench::Error naming the value.
Column parseColumn(std::string_view name);
/// The column of a difficulty.
inline Column columnOf(Difficulty d) { return static_cast<Column>(static_cast<int>(d)); }

/// One table cell.
struct Cell {
  /// Episodes in the means; for Average, the sum over difficulties.
  /// kUnknownEpisodes for published rows, whose counts we do not have.
  int episodes = 0;
  int invalid = 0;  ///< InvalidEpisode records left out of the means
  /// Success rate and SPL in percent (0-100); NaN when the cell is empty.
  double success = std::numeric_limits<double>::quiet_NaN();
  double spl = std::numeric_limits<double>::quiet_NaN();

  bool empty() const { return episodes == 0; }
};

/// Episode count of rows transcribed from a paper.
inline constexpr int kUnknownEpisodes = -1;

/// One table row: an agent's cells, [path type][column].
struct TableRow {
  std::string agent;  ///< row label
  std::array<std::array<Cell, 4>, 2> cells{};

  Cell& at(PathType p, Column c) { return cells[static_cast<int>(p)][static_cast<int>(c)]; }
  const Cell& at(PathType p, Column c) const {
    return cells[static_cast<int>(p)][static_cast<int>(c)];
  }
};

/// Sets the Average cell of each block to the mean of its three difficulty
/// cells (episodes and invalid summed). If any difficulty is empty (a partial
/// run, e.g. --limit) the Average is left empty rather than averaging fewer
/// cells, so it is always comparable with the paper's.
void fillAverages(TableRow& row);

/// Aggregates records into one row per agent, in order of the agents' first
/// appearance. InvalidEpisode records are counted in `invalid` and left out of
/// the means; AgentError, Timeout and StoppedFar count as failures. Means are
/// summed in key order, so the result does not depend on record order
/// (thread count, resumes).
std::vector<TableRow> aggregate(const std::vector<EpisodeResult>& records);

}  // namespace navbench::metrics
