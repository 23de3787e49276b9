#pragma once
// NRNS's training labels, from poses in a train home and its geodesic
// (training may read ground truth; the agent never does):
//  - the distance network's score of a place: 1 - min(d^2, 10) / 10, d the
//    geodesic from it to the goal (0 where the goal cannot be reached);
//  - the switch: positive when the goal view is near in any of NRNS's three
//    tiers (heading difference, floor distance, geodesic over straight-line
//    distance): (60 deg, 1 m, 1.1), (45 deg, 2.25 m, 1.01), (25 deg, 3.5 m,
//    1.001); its closeness 1 - min(rho, 3) / 3; its bearing (cos, sin);
//  - the goal head: (rho, phi), the goal's floor distance and bearing from
//    the view (left positive). NRNS trains it only on pairs passing all its
//    tiers at once (a filter bug: `not A or not B or not C`); here on the
//    switch's positives.
#include "sim/Pose.h"

#include <cstddef>
#include <vector>

namespace navbench::nrns {

/// 1 - min(d^2, 10) / 10; 0 for an infinite or NaN d.
float distanceScore(double geodesic_m);

struct SwitchTier {
  float max_heading_deg, max_distance_m, max_ratio;
};
/// NRNS's three tiers.
const std::vector<SwitchTier>& switchTiers();

struct PairLabel {
  bool near = false;      ///< the switch's label
  float closeness = 0.0f; ///< 1 - min(rho, 3) / 3
  float rho = 0.0f;       ///< floor distance to the goal (m)
  float phi = 0.0f;       ///< the goal's bearing from the view's heading (radians, left positive)
};

/// The labels of a view at `view` for the goal image taken at `goal`, with
/// `geodesic_m` the walking distance between them.
PairLabel pairLabel(const sim::Pose& view, const sim::Pose& goal, double geodesic_m);

/// The steps of a walk of `steps` poses that become explored nodes: every
/// `every`-th from the first, and the last.
std::vector<size_t> nodeSteps(size_t steps, size_t every);

}  // namespace navbench::nrns
