// learn/: tensors from images, the ResNet-18 against torchvision's parameter
// count, the thread setup, and a network that learns a small task.
#include "learn/ResNet.h"
#include "learn/TensorImage.h"
#include "learn/TorchThreads.h"

#include "core/Error.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace navbench::learn {
namespace {

TEST(ResNet18, MatchesTheStandardParameterCount) {
  // torchvision's resnet18(): 11,689,512 parameters (3 channels, width 64, 1000 classes).
  ResNet18 net(ResNetConfig{3, 64, 1000});
  EXPECT_EQ(parameterCount(*net), 11689512);
}

TEST(ResNet18, SevenChannelsAndHalfWidthGiveFeatures) {
  ResNet18 net(ResNetConfig{7, 32, 0});
  net->eval();
  const torch::Tensor y = net->forward(torch::rand({2, 7, 96, 128}));
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{2, 256}));
  EXPECT_EQ(net->outputSize(), 256);
  EXPECT_THROW(net->forward(torch::rand({2, 3, 96, 128})), navbench::Error);
}

TEST(TensorImage, RgbAndDepthBecomeChannelsFirstFloats) {
  cv::Mat rgb(2, 3, CV_8UC3, cv::Scalar(0, 0, 0));
  rgb.at<cv::Vec3b>(1, 2) = cv::Vec3b(255, 51, 0);
  const torch::Tensor t = rgbToTensor(rgb);
  EXPECT_EQ(t.sizes(), (std::vector<int64_t>{3, 2, 3}));
  EXPECT_FLOAT_EQ(t[0][1][2].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(t[1][1][2].item<float>(), 0.2f);
  EXPECT_FLOAT_EQ(t[0][0][0].item<float>(), 0.0f);
  cv::Mat depth(2, 2, CV_32FC1, cv::Scalar(2.5f));
  depth.at<float>(0, 1) = 50.0f;  // beyond max_depth: clipped
  const torch::Tensor d = depthToTensor(depth, 10.0f);
  EXPECT_EQ(d.sizes(), (std::vector<int64_t>{1, 2, 2}));
  EXPECT_FLOAT_EQ(d[0][0][0].item<float>(), 0.25f);
  EXPECT_FLOAT_EQ(d[0][0][1].item<float>(), 1.0f);
  const cv::Mat back = tensorToMat(t);
  EXPECT_EQ(back.type(), CV_32FC3);
  EXPECT_FLOAT_EQ(back.at<cv::Vec3f>(1, 2)[1], 0.2f);
}

TEST(TensorImage, ViewSharesTheImageMemory) {
  cv::Mat depth(4, 5, CV_32FC1, cv::Scalar(1.0f));
  const torch::Tensor v = viewOf(depth);
  EXPECT_EQ(v.data_ptr<float>(), reinterpret_cast<float*>(depth.data));
  depth.at<float>(3, 4) = 7.0f;
  EXPECT_FLOAT_EQ(v[3][4][0].item<float>(), 7.0f);
  EXPECT_THROW(viewOf(cv::Mat(4, 5, CV_8UC1)), navbench::Error);
  EXPECT_THROW(rgbToTensor(depth), navbench::Error);
  EXPECT_THROW(depthToTensor(cv::Mat()), navbench::Error);
}

TEST(TorchThreads, FollowTheBudget) {
  configureTorchThreads(1);
  EXPECT_EQ(torchThreads(), 1);
  configureTorchThreads(2);
  EXPECT_EQ(torchThreads(), 2);
  EXPECT_THROW(configureTorchThreads(0), navbench::Error);
}

TEST(ResNet18, LearnsWhereABrightSquareIs) {
  // Regress the (x, y) of a bright 8x8 square in a 32x32 image: after 80
  // Adam steps the error is well below always answering the mean position.
  torch::manual_seed(3);
  configureTorchThreads(1);  // tests run side by side under ctest -j
  ResNet18 net(ResNetConfig{1, 8, 2});
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(3e-3));
  auto batch = [](int n) {
    torch::Tensor pos = torch::randint(0, 24, {n, 2});
    torch::Tensor img = torch::zeros({n, 1, 32, 32});
    for (int i = 0; i < n; ++i) {
      const int64_t x = pos[i][0].item<int64_t>(), y = pos[i][1].item<int64_t>();
      img[i][0].slice(0, y, y + 8).slice(1, x, x + 8).fill_(1.0);
    }
    return std::make_pair(img, pos.to(torch::kFloat32) / 24.0);
  };
  for (int step = 0; step < 80; ++step) {
    auto [x, target] = batch(32);
    const torch::Tensor loss = torch::mse_loss(net->forward(x), target);
    opt.zero_grad();
    loss.backward();
    opt.step();
  }
  net->eval();
  torch::NoGradGuard no_grad;
  auto [x, target] = batch(256);
  const double model = torch::mse_loss(net->forward(x), target).item<double>();
  const double baseline = torch::mse_loss(target.mean(0).expand_as(target), target).item<double>();
  EXPECT_LT(model, 0.3 * baseline) << "model " << model << " baseline " << baseline;
}

}  // namespace
}  // namespace navbench::learn
