#include "agents/GridDistance.h"

#include "core/Error.h"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace navbench::agents {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kDiagonal = 1.41421356f;
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

bool inside(const cv::Mat& m, int x, int y) { return x >= 0 && y >= 0 && x < m.cols && y < m.rows; }

/// Whether the step from (x, y) by neighbour k is allowed on `passable`.
bool canStep(const cv::Mat& passable, int x, int y, int k) {
  const int nx = x + kDx[k], ny = y + kDy[k];
  if (!inside(passable, nx, ny) || !passable.at<uint8_t>(ny, nx)) return false;
  // A diagonal step needs both side cells free: no cutting a wall's corner.
  return k < 4 || (passable.at<uint8_t>(y, nx) && passable.at<uint8_t>(ny, x));
}

void requireGrid(const cv::Mat& passable, const char* what) {
  if (passable.empty() || passable.type() != CV_8UC1)
    fail("{}: the grid must be a non-empty CV_8U image, got {}x{} of type {}", what, passable.cols, passable.rows,
         passable.type());
}

}  // namespace

cv::Mat gridDistances(const cv::Mat& passable, const std::vector<cv::Point>& sources) {
  requireGrid(passable, "gridDistances");
  cv::Mat dist(passable.size(), CV_32F, cv::Scalar(kInf));
  using Item = std::pair<float, int>;  // distance, y * cols + x
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (const cv::Point& s : sources) {
    if (!inside(passable, s.x, s.y) || !passable.at<uint8_t>(s)) continue;
    dist.at<float>(s) = 0.0f;
    open.push({0.0f, s.y * passable.cols + s.x});
  }
  while (!open.empty()) {
    const auto [d, index] = open.top();
    open.pop();
    const int x = index % passable.cols, y = index / passable.cols;
    if (d > dist.at<float>(y, x)) continue;  // a stale entry
    for (int k = 0; k < 8; ++k) {
      if (!canStep(passable, x, y, k)) continue;
      const int nx = x + kDx[k], ny = y + kDy[k];
      const float nd = d + (k < 4 ? 1.0f : kDiagonal);
      float& cur = dist.at<float>(ny, nx);
      if (nd < cur) {
        cur = nd;
        open.push({nd, ny * passable.cols + nx});
      }
    }
  }
  return dist;
}

cv::Mat fastMarching(const cv::Mat& passable, const std::vector<cv::Point>& sources) {
  requireGrid(passable, "fastMarching");
  cv::Mat t(passable.size(), CV_32F, cv::Scalar(kInf));
  cv::Mat frozen(passable.size(), CV_8U, cv::Scalar(0));
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> band;
  // Seeds: the cells within kSeedRadius of a source start at their
  // Euclidean distance (a point source's first-order front is poor near the
  // source, and that error would carry outwards: 4.5% at 20 cells, 3.2% so).
  constexpr int kSeedRadius = 3;
  for (const cv::Point& s : sources) {
    if (!inside(passable, s.x, s.y) || !passable.at<uint8_t>(s)) continue;
    for (int dy = -kSeedRadius; dy <= kSeedRadius; ++dy)
      for (int dx = -kSeedRadius; dx <= kSeedRadius; ++dx) {
        const int x = s.x + dx, y = s.y + dy;
        const float e = std::sqrt(static_cast<float>(dx * dx + dy * dy));
        if (e > kSeedRadius || !inside(passable, x, y) || !passable.at<uint8_t>(y, x)) continue;
        // Only where the straight line from the source is clear.
        bool clear = true;
        for (int i = 1; i < 8 && clear; ++i) {
          const int lx = s.x + static_cast<int>(std::lround(dx * i / 8.0)), ly = s.y + static_cast<int>(std::lround(dy * i / 8.0));
          clear = passable.at<uint8_t>(ly, lx) != 0;
        }
        if (!clear || e >= t.at<float>(y, x)) continue;
        t.at<float>(y, x) = e;
        band.push({e, y * passable.cols + x});
      }
  }
  // The smaller frozen neighbour value along one axis (inf when none).
  const auto upwind = [&](int x, int y, int dx, int dy) {
    float best = kInf;
    for (int sgn : {-1, 1}) {
      const int nx = x + sgn * dx, ny = y + sgn * dy;
      if (inside(passable, nx, ny) && frozen.at<uint8_t>(ny, nx)) best = std::min(best, t.at<float>(ny, nx));
    }
    return best;
  };
  while (!band.empty()) {
    const auto [d, index] = band.top();
    band.pop();
    const int x = index % passable.cols, y = index / passable.cols;
    if (frozen.at<uint8_t>(y, x) || d > t.at<float>(y, x)) continue;
    frozen.at<uint8_t>(y, x) = 1;
    for (int k = 0; k < 4; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (!inside(passable, nx, ny) || !passable.at<uint8_t>(ny, nx) || frozen.at<uint8_t>(ny, nx)) continue;
      // Solve (T - a)^2 + (T - b)^2 = 1 with the upwind values a <= b; one
      // axis alone when the other is too far behind to help.
      float a = upwind(nx, ny, 1, 0), b = upwind(nx, ny, 0, 1);
      if (a > b) std::swap(a, b);
      float nt = a + 1.0f;
      if (std::isfinite(b) && b - a < 1.0f) nt = 0.5f * (a + b + std::sqrt(2.0f - (a - b) * (a - b)));
      float& cur = t.at<float>(ny, nx);
      if (nt < cur) {
        cur = nt;
        band.push({nt, ny * passable.cols + nx});
      }
    }
  }
  return t;
}

float freeGridDistance(cv::Point a, cv::Point b) {
  const int dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
  return static_cast<float>(std::max(dx, dy) - std::min(dx, dy)) + kDiagonal * static_cast<float>(std::min(dx, dy));
}

std::vector<cv::Point> descend(const cv::Mat& distances, const cv::Mat& passable, cv::Point from) {
  if (distances.size() != passable.size() || distances.type() != CV_32FC1 || passable.type() != CV_8UC1)
    fail("descend: the distances (CV_32F) and the grid (CV_8U) must have one size, got {}x{} and {}x{}",
         distances.cols, distances.rows, passable.cols, passable.rows);
  std::vector<cv::Point> path;
  if (!inside(distances, from.x, from.y) || !std::isfinite(distances.at<float>(from))) return path;
  path.push_back(from);
  cv::Point at = from;
  while (distances.at<float>(at) > 0.0f) {
    cv::Point best = at;
    float bestD = distances.at<float>(at);
    for (int k = 0; k < 8; ++k) {
      if (!canStep(passable, at.x, at.y, k)) continue;
      const int nx = at.x + kDx[k], ny = at.y + kDy[k];
      if (distances.at<float>(ny, nx) < bestD) {
        bestD = distances.at<float>(ny, nx);
        best = cv::Point(nx, ny);
      }
    }
    if (best == at) break;  // cannot happen on a Dijkstra field; never loop
    at = best;
    path.push_back(at);
  }
  return path;
}

}  // namespace navbench::agents
