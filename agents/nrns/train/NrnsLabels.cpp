#include "agents/nrns/train/NrnsLabels.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>

namespace navbench::nrns {

float distanceScore(double d) {
  if (!std::isfinite(d)) return 0.0f;
  return static_cast<float>(1.0 - std::min(d * d, 10.0) / 10.0);
}

const std::vector<SwitchTier>& switchTiers() {
  static const std::vector<SwitchTier> tiers = {{60.0f, 1.0f, 1.1f}, {45.0f, 2.25f, 1.01f}, {25.0f, 3.5f, 1.001f}};
  return tiers;
}

PairLabel pairLabel(const sim::Pose& view, const sim::Pose& goal, double geodesic_m) {
  view.requireFinite("NRNS label view");
  goal.requireFinite("NRNS label goal");
  PairLabel l;
  const Eigen::Vector3f d = goal.position - view.position;
  l.rho = std::hypot(d.x(), d.z());
  l.phi = l.rho > 1e-6f ? sim::wrapAngle(sim::yawTowards(view.position, goal.position) - view.yaw) : 0.0f;
  l.closeness = 1.0f - std::min(l.rho, 3.0f) / 3.0f;
  const float heading = sim::radToDeg(std::abs(sim::wrapAngle(goal.yaw - view.yaw)));
  // Geodesic over straight line; a goal where the view stands counts as straight.
  const double ratio = l.rho > 1e-6f ? geodesic_m / l.rho : 1.0;
  for (const SwitchTier& t : switchTiers())
    l.near = l.near || (heading <= t.max_heading_deg && l.rho <= t.max_distance_m && ratio <= t.max_ratio);
  return l;
}

std::vector<size_t> nodeSteps(size_t steps, size_t every) {
  if (every == 0) fail("NRNS node steps: every must be >= 1");
  std::vector<size_t> out;
  for (size_t i = 0; i < steps; i += every) out.push_back(i);
  if (steps > 0 && out.back() != steps - 1) out.push_back(steps - 1);
  return out;
}

}  // namespace navbench::nrns
