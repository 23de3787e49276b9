#pragma once
// Summary figures of an episode dataset per split: counts, geodesic length,
// geodesic/euclidean ratio and heading change, with histograms. Everything is
// computed from the episode files alone (no scene needed).
#include "episodes/Episode.h"

#include <string>
#include <vector>

namespace navbench::episodes {

/// Counts of values in [edges[i], edges[i+1]); values below edges.front() go
/// to `below`, values >= edges.back() to `above`.
struct Histogram {
  std::vector<double> edges;
  std::vector<int> counts;  ///< edges.size() - 1 bins
  int below = 0;
  int above = 0;

  explicit Histogram(std::vector<double> bin_edges = {});
  void add(double value);
};

/// Minimum, mean and maximum of a series; all 0 when empty.
struct Summary {
  double min = 0.0;
  double mean = 0.0;
  double max = 0.0;
};

struct SplitStats {
  Split split;
  int episodes = 0;
  int scenes = 0;             ///< distinct scene ids
  Summary geodesic;           ///< length_shortest, meters
  Summary euclidean;          ///< start -> goal straight line, meters
  Summary ratio;              ///< geodesic / euclidean
  Summary heading_deg;        ///< start -> goal rotation change, degrees
  Histogram geodesic_hist;    ///< 0.5 m bins over [1.5, 10]
  Histogram ratio_hist;       ///< 0.9, 1.05, 1.1, 1.15, 1.2, 1.3, 1.5, 2, 3
  Histogram heading_hist;     ///< 15-degree bins over [0, 180]
};

/// One entry per split in kAllSplits order (splits without episodes included,
/// with episodes = 0).
std::vector<SplitStats> computeStats(const std::vector<Episode>& episodes);

/// Human-readable report of `stats` (one block per split with episodes).
std::string formatStats(const std::vector<SplitStats>& stats);
/// Machine-readable report: {"total": N, "splits": [{...}, ...]}.
std::string statsToJson(const std::vector<SplitStats>& stats);

}  // namespace navbench::episodes
