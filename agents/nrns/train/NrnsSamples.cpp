#include "agents/nrns/train/NrnsSamples.h"

#include "agents/nrns/train/NrnsLabels.h"

namespace navbench::nrns {

std::vector<GraphSample> walkSamples(const std::vector<WalkNode>& walk, const GoalDistance& distance,
                                     const TopoGraphConfig& config, float ghost_feature) {
  std::vector<GraphSample> out;
  TopoGraph graph(config);
  for (size_t i = 0; i < walk.size(); ++i) {
    const size_t node = graph.addExplored(walk[i].pose, walk[i].feature);
    // Only this node's ghosts: earlier ones were explored or passed by.
    for (size_t g = 0; g < graph.ghosts().size(); ++g) graph.dropGhost(g);
    std::vector<Eigen::Vector3f> truth;  // by ghost index: where it truly lies
    for (const Ghost& g : walk[i].ghosts) {
      if (!g.valid) continue;
      const size_t k = graph.addGhost(node, g.angle_rad, g.distance_m);
      truth.resize(k + 1, Eigen::Vector3f::Zero());
      truth[k] = pointAt(walk[i].true_pose, g.angle_rad, g.distance_m);
    }
    GraphSample s;
    s.graph = graphTensors(graph, ghost_feature);
    if (s.graph.ghost_of_node.empty()) continue;
    for (size_t g : s.graph.ghost_of_node) s.labels.push_back(distanceScore(distance(truth.at(g))));
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace navbench::nrns
