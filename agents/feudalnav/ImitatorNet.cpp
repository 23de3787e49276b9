// The imitator loader (HlmModel.h).
#include "agents/feudalnav/ImitatorNet.h"

#include "agents/feudalnav/HlmModel.h"
#include "learn/TorchIo.h"
#include "learn/TorchThreads.h"

#include <algorithm>
#include <filesystem>
#include <thread>

namespace navbench::feudalnav {

namespace {

class TorchImitator final : public IsomapImitator {
 public:
  explicit TorchImitator(const std::filesystem::path& path) {
    learn::loadModule(*net_, path);
    net_->eval();
  }
  void project(const float* features, size_t count, std::vector<float>& out) override {
    torch::NoGradGuard no_grad;
    const torch::Tensor x =
        torch::from_blob(const_cast<float*>(features), {static_cast<int64_t>(count), kLatentDimension});
    const torch::Tensor y = net_->forward(x).contiguous();
    out.assign(y.data_ptr<float>(), y.data_ptr<float>() + y.numel());
  }

 private:
  ImitatorNet net_;
};

}  // namespace

std::unique_ptr<IsomapImitator> loadIsomapImitator(const std::string& model_dir, int threads) {
  learn::configureTorchThreads(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  return std::make_unique<TorchImitator>(std::filesystem::path(model_dir) / "imitator.pt");
}

}  // namespace navbench::feudalnav
