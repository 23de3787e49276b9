#include "agents/ddppo/DdppoNet.h"

#include "core/Error.h"

#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>

namespace navbench::ddppo {

void packFrame(const cv::Mat& rgb, const cv::Mat& depth, int size, uint8_t* out) {
  if (rgb.type() != CV_8UC3 || depth.type() != CV_32FC1 || rgb.size() != depth.size())
    fail("ddppo: frames must be RGB CV_8UC3 and depth CV_32FC1 of one size (got {}x{} and {}x{})", rgb.cols, rgb.rows,
         depth.cols, depth.rows);
  if (rgb.cols < rgb.rows) fail("ddppo: a {}x{} frame is taller than wide", rgb.cols, rgb.rows);
  const cv::Rect crop((rgb.cols - rgb.rows) / 2, 0, rgb.rows, rgb.rows);
  cv::Mat c = rgb(crop), d = depth(crop);
  if (c.rows != size) {
    cv::resize(c, c, cv::Size(size, size), 0, 0, cv::INTER_NEAREST_EXACT);
    cv::resize(d, d, cv::Size(size, size), 0, 0, cv::INTER_NEAREST_EXACT);
  }
  const size_t plane = static_cast<size_t>(size) * static_cast<size_t>(size);
  for (int y = 0; y < size; ++y) {
    const cv::Vec3b* p = c.ptr<cv::Vec3b>(y);
    const float* q = d.ptr<float>(y);
    for (int x = 0; x < size; ++x) {
      const size_t i = static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x);
      out[i] = p[x][0];
      out[plane + i] = p[x][1];
      out[2 * plane + i] = p[x][2];
      const float v = std::isfinite(q[x]) ? std::clamp(q[x] / kDepthRangeM, 0.0f, 1.0f) : 0.0f;
      out[3 * plane + i] = static_cast<uint8_t>(std::lround(v * 255.0f));
    }
  }
}

namespace {
torch::nn::Conv2dOptions conv(int in, int out, int k, int stride, int pad) {
  return torch::nn::Conv2dOptions(in, out, k).stride(stride).padding(pad);
}
}  // namespace

DdppoNetImpl::DdppoNetImpl(const PolicyShape& s) : shape(s) {
  if (s.size < 16 || s.size % 16 != 0) fail("ddppo: frame size {} must be a positive multiple of 16", s.size);
  // A patchifying first layer brings any size to 16 x 16, then two stride-2
  // convolutions to 4 x 4: the cost hardly grows with the size.
  const int patch = s.size / 16, c = s.cnn_channels, half = std::max(1, c / 2);
  cnn = register_module("cnn", torch::nn::Sequential(
                                   torch::nn::Conv2d(conv(4, half, patch, patch, 0)), torch::nn::ReLU(),
                                   torch::nn::Conv2d(conv(half, c, 3, 2, 1)), torch::nn::ReLU(),
                                   torch::nn::Conv2d(conv(c, c, 3, 2, 1)), torch::nn::ReLU(), torch::nn::Flatten()));
  project = register_module("project", torch::nn::Linear(c * 16, s.embedding));
  action = register_module("action", torch::nn::Embedding(kActionTokens, 32));
  fuse = register_module("fuse", torch::nn::Linear(2 * s.embedding + 32, s.hidden));
  gru = register_module("gru", torch::nn::GRUCell(s.hidden, s.hidden));
  actor = register_module("actor", torch::nn::Linear(s.hidden, kActions));
  critic = register_module("critic", torch::nn::Linear(s.hidden, 1));
  // Habitat's heads: orthogonal, gain 0.01 for the actor (near-uniform at
  // first), 1 for the critic; zero biases.
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(actor->weight, 0.01);
  torch::nn::init::zeros_(actor->bias);
  torch::nn::init::orthogonal_(critic->weight, 1.0);
  torch::nn::init::zeros_(critic->bias);
}

torch::Tensor DdppoNetImpl::encode(const torch::Tensor& frames) {
  // mul_ in place: half the time of a division into a new tensor (bench ddppo).
  return torch::relu(project(cnn->forward(frames.to(torch::kFloat32).mul_(1.0 / 255.0))));
}

std::pair<torch::Tensor, torch::Tensor> DdppoNetImpl::step(const torch::Tensor& frame, const torch::Tensor& goal,
                                                           const torch::Tensor& previous, torch::Tensor& h) {
  const torch::Tensor x = torch::relu(fuse(torch::cat({frame, goal, action(previous)}, 1)));
  h = gru(x, h);
  return {actor(h), critic(h).squeeze(1)};
}

std::pair<torch::Tensor, torch::Tensor> DdppoNetImpl::unroll(const torch::Tensor& frames, const torch::Tensor& goals,
                                                             const torch::Tensor& previous, const torch::Tensor& masks,
                                                             torch::Tensor h) {
  // Only the recurrence is a loop: the layers around it run on all T x N
  // steps at once (per-step calls cost more in overhead than in arithmetic).
  const int64_t t_len = frames.size(0);
  const torch::Tensor x = torch::relu(fuse(torch::cat({frames, goals, action(previous)}, 2)));
  std::vector<torch::Tensor> hs;
  hs.reserve(static_cast<size_t>(t_len));
  for (int64_t t = 0; t < t_len; ++t) {
    h = gru(x[t], h * masks[t].unsqueeze(1));
    hs.push_back(h);
  }
  const torch::Tensor all = torch::stack(hs);
  return {actor(all), critic(all).squeeze(2)};
}

sim::Action toAction(int64_t index) {
  switch (index) {
    case kForward: return sim::Action::MoveForward;
    case kLeft: return sim::Action::TurnLeft;
    case kRight: return sim::Action::TurnRight;
    default: return sim::Action::Stop;
  }
}

}  // namespace navbench::ddppo
