#pragma once
// NRNS's three networks in one module, so one file (nets.pt), one optimiser
// and one checkpoint hold them: the distance GCN (DistanceGcn.h), the switch
// and the goal head (TargetHeads.h). Torch code: built into the torch plugin only.
#include "agents/nrns/DistanceGcn.h"
#include "agents/nrns/GraphTensors.h"
#include "agents/nrns/TargetHeads.h"

namespace navbench::nrns {

struct NrnsNetworksImpl : torch::nn::Module {
  NrnsNetworksImpl(int64_t feature_dim, int64_t hidden);
  DistanceGcn gcn{nullptr};
  SwitchMlp switch_head{nullptr};
  GoalMlp goal_head{nullptr};
};
TORCH_MODULE(NrnsNetworks);

/// The distance network's inputs of one graph: x, edges, edge features.
struct GraphInput {
  torch::Tensor x, edges, edge_attr;
};
GraphInput graphInput(const GraphTensors& g);

}  // namespace navbench::nrns
