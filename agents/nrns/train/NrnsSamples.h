#pragma once
// The distance network's training samples from one walk to a goal (NRNS's
// batch_traj_loader): for each prefix of the walk's explored nodes, the graph
// those nodes make (TopoGraph's rules) with the valid ghosts of the prefix's
// last node, each ghost labelled with distanceScore of its walking distance
// to the goal. Walking distances come from the home's geodesic (training may
// read ground truth; the agent never does).
#include "agents/nrns/GraphTensors.h"
#include "agents/nrns/Ghosts.h"

#include <functional>
#include <vector>

namespace navbench::nrns {

/// One explored node of a walk: where the walker's odometry put it (the
/// graph's frame), where it truly stood (the labels'), its view's feature and
/// the ghosts its depth gave (ghostsOf; only valid ones are used).
struct WalkNode {
  sim::Pose pose, true_pose;
  std::vector<float> feature;
  std::vector<Ghost> ghosts;
};

struct GraphSample {
  GraphTensors graph;
  std::vector<float> labels;  ///< one per ghost node (graph.ghost_of_node), in order
  size_t goal = 0;            ///< which goal feature (the caller's numbering: e.g. the walk's)
};

/// Walking distance (m) from a point to the goal; +inf where none.
using GoalDistance = std::function<double(const Eigen::Vector3f&)>;

/// The samples of a walk: one per prefix whose last node has a valid ghost.
std::vector<GraphSample> walkSamples(const std::vector<WalkNode>& walk, const GoalDistance& distance,
                                     const TopoGraphConfig& config = {}, float ghost_feature = kGhostFeature);

}  // namespace navbench::nrns
