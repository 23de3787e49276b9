#pragma once
// Shared by the scenes tests: the built-in test set's homes, generated once
// per test binary, and a whole-home clearance grid built from the layout.
#include "scenes/HomeGenerator.h"
#include "scenes/SceneSet.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <deque>
#include <vector>

namespace navbench::testing {

inline const std::vector<scenes::Home>& testHomes() {
  static const std::vector<scenes::Home> homes = [] {
    std::vector<scenes::Home> out;
    for (const auto& e : scenes::sceneSet("test")) out.push_back(scenes::generateHome(e.seed, e.name));
    return out;
  }();
  return homes;
}

/// Floor-plan grid of a home at `cell` meters: free where a room or doorway
/// is and no obstacle stands. Distances are geodesic over cells whose
/// clearance to anything blocked is >= `clearance` meters.
class PlanGrid {
 public:
  PlanGrid(const scenes::HomeLayout& l, float cell = 0.05f, float clearance = 0.15f) : l_(l), cell_(cell) {
    nx_ = static_cast<int>(std::ceil(l.bounds.width() / cell)) + 2;
    nz_ = static_cast<int>(std::ceil(l.bounds.depth() / cell)) + 2;
    cv::Mat occ(nz_, nx_, CV_8UC1, cv::Scalar(0));
    auto paint = [&](const scenes::FloorRect& r, uint8_t v) {
      for (int j = 0; j < nz_; ++j)
        for (int i = 0; i < nx_; ++i) {
          const float x = l.bounds.x0 + (i - 0.5f) * cell, z = l.bounds.z0 + (j - 0.5f) * cell;
          if (r.contains(x, z)) occ.at<uint8_t>(j, i) = v;
        }
    };
    for (const auto& r : l.rooms) paint(r.footprint, 255);
    for (const auto& d : l.doors) paint(d.opening, 255);
    for (const auto& o : l.obstacles) paint(o.footprint, 0);
    cv::Mat dist;
    cv::distanceTransform(occ, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    ok_ = dist * cell - 0.5f * cell >= clearance;
  }
  cv::Point cellOf(const Eigen::Vector3f& p) const {
    return {static_cast<int>((p.x() - l_.bounds.x0) / cell_ + 0.5f), static_cast<int>((p.z() - l_.bounds.z0) / cell_ + 0.5f)};
  }
  bool free(const Eigen::Vector3f& p) const { return ok_.at<uint8_t>(cellOf(p)) != 0; }
  /// Geodesic distances (meters, 8-connected, -1 = unreachable) from `p`.
  cv::Mat distancesFrom(const Eigen::Vector3f& p) const {
    cv::Mat d(ok_.size(), CV_32FC1, cv::Scalar(-1));
    // Dijkstra on an 8-connected grid (small: a bucketed deque is enough).
    std::vector<std::pair<float, cv::Point>> heap{{0.0f, cellOf(p)}};
    auto cmp = [](const auto& a, const auto& b) { return a.first > b.first; };
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), cmp);
      auto [dd, c] = heap.back();
      heap.pop_back();
      if (d.at<float>(c) >= 0) continue;
      d.at<float>(c) = dd;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const cv::Point q = c + cv::Point(dx, dy);
          if ((dx == 0 && dy == 0) || q.x < 0 || q.y < 0 || q.x >= nx_ || q.y >= nz_) continue;
          if (!ok_.at<uint8_t>(q) || d.at<float>(q) >= 0) continue;
          heap.push_back({dd + cell_ * ((dx && dy) ? 1.41421f : 1.0f), q});
          std::push_heap(heap.begin(), heap.end(), cmp);
        }
    }
    return d;
  }

 private:
  const scenes::HomeLayout& l_;
  float cell_;
  int nx_, nz_;
  cv::Mat ok_;
};

}  // namespace navbench::testing
