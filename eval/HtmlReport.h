#pragma once
// `navbench report`: one self-contained HTML page (no network, no other
// file: pictures are inlined as data: URIs) over one or more run
// directories: Success and SPL bar charts (inline SVG), the paper's Table 1
// layout with its published rows (and Table 2's when the runs are FeudalNav
// ablation rows), per-agent histograms of path length over shortest length,
// a gallery of each split's best, worst and a random episode (trajectory
// pictures where the run has them: `eval --trajectories`) with their
// records, and each run's provenance (revision, models and their hashes,
// config, machine).
//
// The charts block has a fixed geometry, so a browser's rendering can be
// checked by pixels: it sits at the page's top-left corner, kChartsWidth x
// chartsHeight(agents) px. It holds a legend row (a kSwatch x kSwatch square
// per agent) and four charts (Succ, SPL x straight, curved); a bar is
// kBarWidth px wide and lround(percent * kPxPerPercent) px tall, filled with
// chartColour(agent index) and drawn nowhere else on the page.
#include <array>
#include <string>
#include <vector>

namespace navbench::eval {

inline constexpr int kChartsWidth = 1200;
inline constexpr int kSwatch = 12;
inline constexpr int kBarWidth = 14;
inline constexpr double kPxPerPercent = 2.0;

/// Height of the charts block for `agents` measured rows.
int chartsHeight(int agents);
/// The bar colour of the agent at `index` (RGB), distinct for up to 10.
std::array<int, 3> chartColour(int index);

struct ReportRequest {
  std::vector<std::string> run_dirs;
  std::string title = "navbench report";
};

/// The page's HTML. Throws navbench::Error naming the directory or file for
/// a run without records or with a malformed config, provenance or picture.
std::string htmlReport(const ReportRequest& request);

}  // namespace navbench::eval
