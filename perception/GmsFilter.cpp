#include "perception/GmsFilter.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>

namespace navbench::perception {

namespace {

/// Cell (column, row) of p in a grid of `g` cells of w x h pixels whose
/// origin is shifted left and up by (shift_x, shift_y) cells; -1 outside.
int cellOf(const cv::Point2f& p, double cw, double ch, int g, double shift_x, double shift_y) {
  const int cx = static_cast<int>(std::floor(p.x / cw + shift_x));
  const int cy = static_cast<int>(std::floor(p.y / ch + shift_y));
  if (cx < 0 || cy < 0 || cx >= g || cy >= g) return -1;
  return cy * g + cx;
}

/// The matches one shift of a's grid keeps, or-ed into `keep`.
void filterOnce(const std::vector<cv::Point2f>& pa, cv::Size sa, const std::vector<cv::Point2f>& pb, cv::Size sb,
                const GmsConfig& c, double shift_x, double shift_y, std::vector<uint8_t>& keep) {
  const int g = c.grid, cells = g * g;
  const double aw = static_cast<double>(sa.width) / g, ah = static_cast<double>(sa.height) / g;
  const double bw = static_cast<double>(sb.width) / g, bh = static_cast<double>(sb.height) / g;
  const size_t n = pa.size();
  std::vector<int> la(n), lb(n);
  std::vector<int> motion(static_cast<size_t>(cells) * cells, 0);  // matches from cell i of a into cell j of b
  std::vector<int> in_cell(static_cast<size_t>(cells), 0);       // matches starting in cell i of a
  for (size_t k = 0; k < n; ++k) {
    la[k] = cellOf(pa[k], aw, ah, g, shift_x, shift_y);
    lb[k] = cellOf(pb[k], bw, bh, g, 0.0, 0.0);
    if (la[k] < 0 || lb[k] < 0) continue;
    ++motion[static_cast<size_t>(la[k]) * cells + static_cast<size_t>(lb[k])];
    ++in_cell[static_cast<size_t>(la[k])];
  }
  // Each cell of a: its candidate cell of b, or -1 when the block disagrees.
  std::vector<int> pair(static_cast<size_t>(cells), -1);
  for (int i = 0; i < cells; ++i) {
    if (in_cell[static_cast<size_t>(i)] == 0) continue;
    const int* row = &motion[static_cast<size_t>(i) * cells];
    const int j = static_cast<int>(std::max_element(row, row + cells) - row);
    const int ix = i % g, iy = i / g, jx = j % g, jy = j / g;
    double score = 0.0, points = 0.0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int ax = ix + dx, ay = iy + dy, bx = jx + dx, by = jy + dy;
        if (ax < 0 || ay < 0 || ax >= g || ay >= g) continue;
        const int ai = ay * g + ax;
        points += in_cell[static_cast<size_t>(ai)];
        if (bx < 0 || by < 0 || bx >= g || by >= g) continue;
        score += motion[static_cast<size_t>(ai) * cells + static_cast<size_t>(by * g + bx)];
      }
    if (score > c.alpha * std::sqrt(points / 9.0)) pair[static_cast<size_t>(i)] = j;
  }
  for (size_t k = 0; k < n; ++k)
    if (la[k] >= 0 && lb[k] >= 0 && pair[static_cast<size_t>(la[k])] == lb[k]) keep[k] = 1;
}

}  // namespace

std::vector<uint8_t> gmsInliers(const std::vector<cv::Point2f>& pa, cv::Size sa, const std::vector<cv::Point2f>& pb,
                                cv::Size sb, const GmsConfig& c) {
  if (pa.size() != pb.size()) fail("gmsInliers: {} points in a, {} in b", pa.size(), pb.size());
  if (sa.width <= 0 || sa.height <= 0 || sb.width <= 0 || sb.height <= 0)
    fail("gmsInliers: empty image size {}x{} or {}x{}", sa.width, sa.height, sb.width, sb.height);
  if (c.grid < 2) fail("GmsConfig.grid: {} (want >= 2)", c.grid);
  if (!(c.alpha > 0.0)) fail("GmsConfig.alpha: {} (want > 0)", c.alpha);
  std::vector<uint8_t> keep(pa.size(), 0);
  for (const auto& [sx, sy] : {std::pair{0.0, 0.0}, {0.5, 0.0}, {0.0, 0.5}, {0.5, 0.5}})
    filterOnce(pa, sa, pb, sb, c, sx, sy, keep);
  return keep;
}

}  // namespace navbench::perception
