#pragma once
// NRNS's topological graph: explored nodes (places the agent stood, with the
// view's feature) and ghost nodes (places 1 m out that it might explore), in
// the agent's odometry frame. Torch-free: the agent and its trainer share it.
//  - Explored nodes are linked in the order they were visited, and to a new
//    node whenever it stands within link_m / link_deg of an earlier one.
//  - A ghost hangs off the explored node it was seen from; a ghost within
//    absorb_m / absorb_deg of where the agent comes to stand is that place,
//    explored now, and is dropped (NRNS's localize step).
//  - The cost of going for a ghost is NRNS's:
//      10 (1 - score) + 0.25 hops + 0.25 |turn| / 15 degrees,
//    with score the distance network's output (1 - min(d^2, 10) / 10), hops
//    the links of the shortest graph path from the current node to the
//    ghost's parent, and turn the heading change at the parent.
#include "sim/Pose.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace navbench::nrns {

/// The point `distance` out at `angle` (radians, left positive) from
/// `pose`'s heading: where a ghost of a node standing at `pose` lies.
Eigen::Vector3f pointAt(const sim::Pose& pose, float angle, float distance);

struct TopoGraphConfig {
  float link_m = 0.9f, link_deg = 29.0f;     ///< explored-explored links (NRNS's edge rule)
  float absorb_m = 0.25f, absorb_deg = 30.0f;  ///< a ghost this near the agent's place is explored
  float score_weight = 10.0f, hop_weight = 0.25f, turn_weight = 0.25f, turn_unit_deg = 15.0f;
};

struct ExploredNode {
  sim::Pose pose;              ///< odometry frame
  std::vector<float> feature;  ///< the view's feature (the encoder's)
  std::vector<size_t> links;   ///< explored neighbours
};

struct GhostNode {
  Eigen::Vector3f position;    ///< odometry frame
  float heading = 0.0f;        ///< the direction it was seen in (yaw)
  size_t parent = 0;           ///< the explored node it hangs off
  bool alive = true;           ///< false once explored or given up
};

class TopoGraph {
 public:
  explicit TopoGraph(TopoGraphConfig config = {});
  void reset();
  /// The agent stands at `pose` with its view's `feature`: a new explored
  /// node, linked to the previous one and to every near one, absorbing the
  /// ghosts that lie here. Returns its index.
  size_t addExplored(const sim::Pose& pose, std::vector<float> feature);
  /// A ghost of explored node `parent`, `distance` out at `angle` (radians,
  /// left positive) from its heading. Returns its index.
  size_t addGhost(size_t parent, float angle, float distance);
  /// Explored nodes on the shortest path (fewest links) from `from` to `to`,
  /// both included; empty when not connected.
  std::vector<size_t> path(size_t from, size_t to) const;
  /// NRNS's cost of going for ghost `g` from explored node `current` with
  /// the network's `score` for it.
  float cost(size_t current, size_t g, float score) const;
  /// The live ghost of least cost (scores indexed like ghosts()), or
  /// ghosts().size() when none is alive.
  size_t best(size_t current, const std::vector<float>& scores) const;
  void dropGhost(size_t g) { ghosts_.at(g).alive = false; }

  const std::vector<ExploredNode>& explored() const { return explored_; }
  const std::vector<GhostNode>& ghosts() const { return ghosts_; }
  const TopoGraphConfig& config() const { return config_; }

 private:
  TopoGraphConfig config_;
  std::vector<ExploredNode> explored_;
  std::vector<GhostNode> ghosts_;
};

}  // namespace navbench::nrns
