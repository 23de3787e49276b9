#pragma once
// summary.json of a run directory: per agent, the table cells (unrounded
// percentages) plus how episodes ended and mean effort figures.
#include "metrics/Aggregate.h"
#include "metrics/Table.h"

#include <filesystem>
#include <string>
#include <vector>

namespace navbench::metrics {

/// File name of the summary inside a run directory.
inline constexpr const char* kSummaryFileName = "summary.json";

/// Table rows as a JSON document (2-space indent, final newline):
/// [{"agent", "straight": {"easy": {"episodes", "invalid", "success", "spl"},
/// ..., "average": {...}}, "curved": {...}}]; percentages unrounded, null for
/// an empty cell, episodes null when unknown (paper rows).
std::string tableJson(const std::vector<TableRow>& rows);

/// Table 2 rows as tableJson does, each object led by "mpm", "waynet" and
/// "llw" (the labels as printed).
std::string ablationTableJson(const std::vector<AblationRow>& rows);

/// Summary of records as a JSON document (2-space indent, final newline):
/// {"records", "agents": [{"agent", "episodes",
/// "invalid", "terminations": {name: count}, "mean_steps", "mean_collisions",
/// "mean_path_length", "mean_final_distance_to_goal", "total_wall_seconds",
/// "table": <one tableJson row>}]}. Means are over records that count in
/// metrics; null when there are none.
std::string summaryJson(const std::vector<EpisodeResult>& records);

/// Writes summaryJson(records) to RUN_DIR/summary.json (via a temporary file
/// and rename, so a reader never sees half a file). Throws navbench::Error.
void writeSummary(const std::filesystem::path& run_dir, const std::vector<EpisodeResult>& records);

}  // namespace navbench::metrics
