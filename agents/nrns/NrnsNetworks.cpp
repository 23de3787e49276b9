#include "agents/nrns/NrnsNetworks.h"

namespace navbench::nrns {

NrnsNetworksImpl::NrnsNetworksImpl(int64_t feature_dim, int64_t hidden) {
  gcn = register_module("gcn", DistanceGcn(feature_dim, static_cast<int64_t>(kEdgeFeatures), hidden));
  switch_head = register_module("switch_head", SwitchMlp(feature_dim));
  goal_head = register_module("goal_head", GoalMlp(feature_dim));
}

GraphInput graphInput(const GraphTensors& g) {
  const auto n = static_cast<int64_t>(g.nodes), f = static_cast<int64_t>(g.feature_dim);
  const auto e = static_cast<int64_t>(g.edge_from.size());
  GraphInput in;
  in.x = torch::from_blob(const_cast<float*>(g.x.data()), {n, f}, torch::kFloat).clone();
  in.edges = torch::stack({torch::tensor(g.edge_from, torch::kLong), torch::tensor(g.edge_to, torch::kLong)});
  in.edge_attr = e == 0 ? torch::zeros({0, static_cast<int64_t>(kEdgeFeatures)})
                        : torch::from_blob(const_cast<float*>(g.edge_attr.data()),
                                           {e, static_cast<int64_t>(kEdgeFeatures)}, torch::kFloat)
                              .clone();
  return in;
}

}  // namespace navbench::nrns
