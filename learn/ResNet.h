#pragma once
// ResNet-18 (He et al. 2016) written with torch::nn, trained from scratch
// here (no pretrained weights can be downloaded): configurable input channels
// (WayNet reads 7: RGB, depth and a 3-channel memory crop) and width (64 in
// the paper; half width trains ~3x faster on a CPU).
#include <torch/nn.h>

namespace navbench::learn {

struct ResNetConfig {
  int in_channels = 3;  ///< image channels of the input
  int width = 64;       ///< channels of the first stage; stages have width, 2w, 4w, 8w
  int outputs = 0;      ///< > 0: a final Linear(8w, outputs); 0: the 8w pooled features
};

/// Two 3x3 convolutions with batch norm and a shortcut (1x1 when the shape changes).
struct BasicBlockImpl : torch::nn::Module {
  BasicBlockImpl(int in, int out, int stride);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr};
  torch::nn::BatchNorm2d bn1{nullptr}, bn2{nullptr};
  torch::nn::Sequential downsample{nullptr};
};
TORCH_MODULE(BasicBlock);

struct ResNet18Impl : torch::nn::Module {
  explicit ResNet18Impl(const ResNetConfig& config = {});
  /// N x in_channels x H x W -> N x outputs (or N x 8w features).
  torch::Tensor forward(const torch::Tensor& x);
  /// Channels of forward()'s output.
  int outputSize() const { return config_.outputs > 0 ? config_.outputs : 8 * config_.width; }

 private:
  ResNetConfig config_;
  torch::nn::Conv2d stem{nullptr};
  torch::nn::BatchNorm2d stem_bn{nullptr};
  torch::nn::Sequential layer1{nullptr}, layer2{nullptr}, layer3{nullptr}, layer4{nullptr};
  torch::nn::Linear head{nullptr};
};
TORCH_MODULE(ResNet18);

/// Trainable parameters of a module (weights and biases, not BN statistics).
int64_t parameterCount(const torch::nn::Module& module);

}  // namespace navbench::learn
