#pragma once
// Geodesic queries' common ends (internal to nav/): the check of the query
// points, and the world polyline of an answer (the caller's points, the snap
// legs when an endpoint was moved onto the map, the bends in between, and
// its 3-D length). Shared by the region geometry and the grid reference so
// both take and report paths the same way.
#include "core/Error.h"
#include "nav/Geodesic.h"

#include <Eigen/Core>

#include <cmath>
#include <vector>

namespace navbench::nav::detail {

/// Throws navbench::Error when a query point is not finite.
inline void requireFinite(const Eigen::Vector3f& p, const char* what) {
  if (!p.allFinite()) fail("geodesic: {} point ({}, {}, {}) is not finite", what, p.x(), p.y(), p.z());
}

inline GeodesicPath assemblePath(const Eigen::Vector3f& from, const Eigen::Vector3f& from_snap,
                                 const std::vector<Eigen::Vector3f>& bends, const Eigen::Vector3f& to_snap,
                                 const Eigen::Vector3f& to) {
  GeodesicPath out;
  auto horizontal = [](const Eigen::Vector3f& p, const Eigen::Vector3f& q) {
    return std::hypot(p.x() - q.x(), p.z() - q.z());
  };
  if (horizontal(from, from_snap) > 1e-6f) out.points.push_back(from);
  out.points.push_back(from_snap);
  out.points.insert(out.points.end(), bends.begin(), bends.end());
  if (horizontal(from_snap, to_snap) > 0.0f || !bends.empty()) out.points.push_back(to_snap);
  if (horizontal(to, to_snap) > 1e-6f) out.points.push_back(to);
  double len = 0.0;
  for (size_t i = 1; i < out.points.size(); ++i) len += (out.points[i] - out.points[i - 1]).cast<double>().norm();
  out.distance = static_cast<float>(len);
  return out;
}

}  // namespace navbench::nav::detail
