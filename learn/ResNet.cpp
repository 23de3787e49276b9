#include "learn/ResNet.h"

#include "core/Error.h"

#include <torch/torch.h>

namespace navbench::learn {

namespace nn = torch::nn;

namespace {

nn::Conv2d conv(int in, int out, int kernel, int stride, int padding) {
  return nn::Conv2d(nn::Conv2dOptions(in, out, kernel).stride(stride).padding(padding).bias(false));
}

nn::Sequential stage(int in, int out, int stride) {
  nn::Sequential s;
  s->push_back(BasicBlock(in, out, stride));
  s->push_back(BasicBlock(out, out, 1));
  return s;
}

}  // namespace

BasicBlockImpl::BasicBlockImpl(int in, int out, int stride) {
  conv1 = register_module("conv1", conv(in, out, 3, stride, 1));
  bn1 = register_module("bn1", nn::BatchNorm2d(out));
  conv2 = register_module("conv2", conv(out, out, 3, 1, 1));
  bn2 = register_module("bn2", nn::BatchNorm2d(out));
  if (stride != 1 || in != out) {
    downsample = register_module("downsample", nn::Sequential(conv(in, out, 1, stride, 0), nn::BatchNorm2d(out)));
  }
}

torch::Tensor BasicBlockImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = torch::relu(bn1(conv1(x)));
  y = bn2(conv2(y));
  return torch::relu(y + (downsample ? downsample->forward(x) : x));
}

ResNet18Impl::ResNet18Impl(const ResNetConfig& config) : config_(config) {
  if (config.in_channels < 1 || config.width < 1 || config.outputs < 0)
    fail("ResNet-18: bad config (in_channels {}, width {}, outputs {})", config.in_channels, config.width,
         config.outputs);
  const int w = config.width;
  stem = register_module("stem", conv(config.in_channels, w, 7, 2, 3));
  stem_bn = register_module("stem_bn", nn::BatchNorm2d(w));
  layer1 = register_module("layer1", stage(w, w, 1));
  layer2 = register_module("layer2", stage(w, 2 * w, 2));
  layer3 = register_module("layer3", stage(2 * w, 4 * w, 2));
  layer4 = register_module("layer4", stage(4 * w, 8 * w, 2));
  if (config.outputs > 0) head = register_module("head", nn::Linear(8 * w, config.outputs));
}

torch::Tensor ResNet18Impl::forward(const torch::Tensor& x) {
  if (x.dim() != 4 || x.size(1) != config_.in_channels)
    fail("ResNet-18: expected N x {} x H x W input, got {} dimensions", config_.in_channels, x.dim());
  torch::Tensor y = torch::max_pool2d(torch::relu(stem_bn(stem(x))), 3, 2, 1);
  y = layer4->forward(layer3->forward(layer2->forward(layer1->forward(y))));
  y = torch::adaptive_avg_pool2d(y, {1, 1}).flatten(1);
  return head ? head(y) : y;
}

int64_t parameterCount(const torch::nn::Module& module) {
  int64_t n = 0;
  for (const torch::Tensor& p : module.parameters()) n += p.numel();
  return n;
}

}  // namespace navbench::learn
