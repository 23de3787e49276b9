#pragma once
// A TopoGraph as the distance network's input (DistanceGcn.h), as flat
// arrays so the agent and its trainer build it alike without torch:
//  - nodes: the explored ones (their features), then the live ghosts (a
//    constant feature, NRNS's placeholder: zeros in its training and 0.5 at
//    its test; here one value for both, ghost_feature);
//  - edges: both directions of every explored link and of every ghost's
//    link to its parent;
//  - edge features: the 4 x 4 rigid transform from the edge's source to its
//    target, row-major (NRNS's flattened inv(A) B), in the floor plane:
//    yaw about +Y and the translation, so 16 numbers.
#include "agents/nrns/TopoGraph.h"

#include <cstddef>
#include <vector>

namespace navbench::nrns {

struct GraphTensors {
  size_t nodes = 0, feature_dim = 0;
  std::vector<float> x;                 ///< nodes x feature_dim
  std::vector<int64_t> edge_from, edge_to;
  std::vector<float> edge_attr;         ///< edges x 16
  std::vector<size_t> ghost_of_node;    ///< for node n >= explored: its ghost index in the graph
  size_t explored = 0;                  ///< the first `explored` nodes are explored ones
};

inline constexpr size_t kEdgeFeatures = 16;
inline constexpr float kGhostFeature = 0.5f;

/// The network's view of `graph`. Throws navbench::Error when explored
/// nodes' features differ in size or are empty.
GraphTensors graphTensors(const TopoGraph& graph, float ghost_feature = kGhostFeature);

/// The 4 x 4 transform taking pose `a`'s frame to pose `b`'s (inv(A) B),
/// row-major; for a ghost, its heading is its yaw.
std::vector<float> relativeTransform(const sim::Pose& a, const sim::Pose& b);

}  // namespace navbench::nrns
