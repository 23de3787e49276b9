#include "agents/bc/BcNets.h"

namespace navbench::bc {

namespace nn = torch::nn;

namespace {
constexpr int kActionEmbedding = 32;
constexpr int kMapFeatures = 128;
}  // namespace

BcGruNetImpl::BcGruNetImpl(int feature_dim, int hidden_size) : hidden(hidden_size) {
  project = register_module("project", nn::Linear(feature_dim, hidden));
  action = register_module("action", nn::Embedding(kActionTokens, kActionEmbedding));
  gru = register_module("gru", nn::GRU(nn::GRUOptions(2 * hidden + kActionEmbedding, hidden)
                                           .num_layers(2)
                                           .dropout(0.2)
                                           .batch_first(true)));
  head = register_module("head", nn::Linear(hidden, 4));
}

torch::Tensor BcGruNetImpl::forward(const torch::Tensor& frames, const torch::Tensor& goal,
                                    const torch::Tensor& previous, torch::Tensor& h) {
  const int64_t T = frames.size(1);
  const torch::Tensor f = torch::relu(project->forward(frames));
  const torch::Tensor g = torch::relu(project->forward(goal)).unsqueeze(1).expand({-1, T, -1});
  const torch::Tensor x = torch::cat({f, g, action->forward(previous)}, 2);
  auto [out, h_next] = gru->forward(x, h);
  h = h_next;
  return head->forward(out);
}

BcMapNetImpl::BcMapNetImpl(int feature_dim, int map_width, int hidden) {
  const int w = map_width;
  // A small ResNet: a strided stem (240 -> 120 -> 60), three strided basic
  // blocks (-> 30 -> 15 -> 8), average pooled, to kMapFeatures.
  map_encoder = register_module(
      "map_encoder",
      nn::Sequential(nn::Conv2d(nn::Conv2dOptions(2, w, 5).stride(2).padding(2).bias(false)), nn::BatchNorm2d(w),
                     nn::ReLU(), nn::MaxPool2d(nn::MaxPool2dOptions(3).stride(2).padding(1)),
                     learn::BasicBlock(w, 2 * w, 2), learn::BasicBlock(2 * w, 4 * w, 2),
                     learn::BasicBlock(4 * w, kMapFeatures, 2), nn::AdaptiveAvgPool2d(1), nn::Flatten()));
  project = register_module("project", nn::Linear(feature_dim, kMapFeatures));
  action = register_module("action", nn::Embedding(kActionTokens, kActionEmbedding));
  fc1 = register_module("fc1", nn::Linear(3 * kMapFeatures + kActionEmbedding, hidden));
  fc2 = register_module("fc2", nn::Linear(hidden, 4));
}

torch::Tensor BcMapNetImpl::forward(const torch::Tensor& maps, const torch::Tensor& frame, const torch::Tensor& goal,
                                    const torch::Tensor& previous) {
  const torch::Tensor x = torch::cat({map_encoder->forward(maps), torch::relu(project->forward(frame)),
                                      torch::relu(project->forward(goal)), action->forward(previous)},
                                     1);
  return fc2->forward(torch::relu(fc1->forward(x)));
}

torch::Tensor mapChannels(const uint8_t* cells, int64_t count, int size) {
  const torch::Tensor c = torch::from_blob(const_cast<uint8_t*>(cells), {count, 1, size, size}, torch::kUInt8);
  return torch::cat({c.eq(kOccupied), c.ne(kUnknown)}, 1).to(torch::kFloat32);
}

}  // namespace navbench::bc
