#pragma once
// Batches and losses of NRNS's networks (torch): graphs concatenated into
// one disconnected graph for the distance network, and its MSE on the ghost
// nodes only (NRNS's loss).
#include "agents/nrns/DistanceGcn.h"
#include "agents/nrns/train/NrnsSamples.h"

#include <torch/torch.h>

#include <vector>

namespace navbench::nrns {

struct GraphBatch {
  torch::Tensor x;          ///< N x F, every graph's nodes in turn
  torch::Tensor edges;      ///< 2 x E, offset to the batch's node numbering
  torch::Tensor edge_attr;  ///< E x 16
  torch::Tensor goal;       ///< N x F: each node's graph's goal feature
  torch::Tensor ghosts;     ///< G (int64): the ghost nodes' indices
  torch::Tensor labels;     ///< G
};

/// The samples `pick` of `all` as one batch; `goals` holds the goal
/// features (goal_dim each) that GraphSample::goal indexes. Throws
/// navbench::Error for an empty pick, features of mixed size or a goal out
/// of range.
GraphBatch batchGraphs(const std::vector<GraphSample>& all, const std::vector<size_t>& pick,
                       const std::vector<float>& goals);

/// MSE between the network's scores of the ghost nodes and their labels.
torch::Tensor ghostLoss(DistanceGcn& net, const GraphBatch& batch);

}  // namespace navbench::nrns
