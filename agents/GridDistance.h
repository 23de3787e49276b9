#pragma once
// Walking distances on a 2-D occupancy grid, for agents that plan on their
// own egocentric maps (NRNS's ghost validity, backtracking and last mile).
// Two fields: Dijkstra over the 8-connected grid (a step to a side neighbour
// costs one cell, to a diagonal one sqrt(2), and a diagonal step may not cut
// a blocked cell's corner), whose octile distances overestimate straight
// lines by up to 8% (at 22.5 degrees); and fast marching, close to Euclidean,
// for ratios of a walk to a straight line.
#include <opencv2/core.hpp>

#include <vector>

namespace navbench::agents {

/// Distances in cells from every source to every cell of `passable` (CV_8U,
/// nonzero = passable) as CV_32F; +inf where no path exists, and at blocked
/// cells. Sources outside the grid or on blocked cells are ignored. Throws
/// navbench::Error for an empty or non-CV_8U grid.
cv::Mat gridDistances(const cv::Mat& passable, const std::vector<cv::Point>& sources);

/// Distances in cells by fast marching (first-order upwind solution of the
/// eikonal equation |grad T| = 1 on the 4-connected grid, as scikit-fmm's,
/// which NRNS uses): close to Euclidean in every direction (a few percent
/// long near the diagonals close to a source), where octile distances are up
/// to 8% long. Same conventions as gridDistances.
cv::Mat fastMarching(const cv::Mat& passable, const std::vector<cv::Point>& sources);

/// The octile distance in cells between two cells of an empty grid.
float freeGridDistance(cv::Point a, cv::Point b);

/// The path from `from` down `distances` (gridDistances of `passable`) to a
/// source (cells, `from` first, the source last): each step to the allowed
/// neighbour of least distance. Empty when `from` is outside the grid or
/// unreachable.
std::vector<cv::Point> descend(const cv::Mat& distances, const cv::Mat& passable, cv::Point from);

}  // namespace navbench::agents
