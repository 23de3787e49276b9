#include "agents/nrns/train/NrnsFit.h"

#include "core/Error.h"

namespace navbench::nrns {

GraphBatch batchGraphs(const std::vector<GraphSample>& all, const std::vector<size_t>& pick,
                       const std::vector<float>& goals) {
  if (pick.empty()) fail("NRNS batch: no graph picked");
  const size_t f = all.at(pick[0]).graph.feature_dim;
  if (f == 0 || goals.size() % f != 0) fail("NRNS batch: goal features are not {}-d", f);
  std::vector<float> x, attr, goal, labels;
  std::vector<int64_t> from, to, ghosts;
  int64_t offset = 0;
  for (size_t p : pick) {
    const GraphSample& s = all.at(p);
    const GraphTensors& g = s.graph;
    if (g.feature_dim != f) fail("NRNS batch: graph {} has {}-d features, graph {} {}-d", p, g.feature_dim, pick[0], f);
    if ((s.goal + 1) * f > goals.size()) fail("NRNS batch: graph {} names goal {} of {}", p, s.goal, goals.size() / f);
    x.insert(x.end(), g.x.begin(), g.x.end());
    for (size_t n = 0; n < g.nodes; ++n) goal.insert(goal.end(), goals.begin() + s.goal * f, goals.begin() + (s.goal + 1) * f);
    for (size_t e = 0; e < g.edge_from.size(); ++e) {
      from.push_back(g.edge_from[e] + offset);
      to.push_back(g.edge_to[e] + offset);
    }
    attr.insert(attr.end(), g.edge_attr.begin(), g.edge_attr.end());
    for (size_t k = 0; k < g.ghost_of_node.size(); ++k) ghosts.push_back(offset + static_cast<int64_t>(g.explored + k));
    labels.insert(labels.end(), s.labels.begin(), s.labels.end());
    offset += static_cast<int64_t>(g.nodes);
  }
  const auto floats = [](std::vector<float>& v, int64_t cols) {
    return torch::from_blob(v.data(), {static_cast<int64_t>(v.size()) / cols, cols}, torch::kFloat).clone();
  };
  GraphBatch b;
  const int64_t fd = static_cast<int64_t>(f);
  b.x = floats(x, fd);
  b.goal = floats(goal, fd);
  b.edge_attr = attr.empty() ? torch::zeros({0, static_cast<int64_t>(kEdgeFeatures)}) : floats(attr, kEdgeFeatures);
  b.edges = torch::stack({torch::tensor(from, torch::kLong), torch::tensor(to, torch::kLong)});
  b.ghosts = torch::tensor(ghosts, torch::kLong);
  b.labels = torch::tensor(labels, torch::kFloat);
  return b;
}

torch::Tensor ghostLoss(DistanceGcn& net, const GraphBatch& b) {
  const torch::Tensor scores = net->forward(b.x, b.edges, b.edge_attr, b.goal);
  return torch::mse_loss(scores.index_select(0, b.ghosts), b.labels);
}

}  // namespace navbench::nrns
