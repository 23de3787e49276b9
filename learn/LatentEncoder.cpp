#include "learn/LatentEncoder.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "learn/Contrastive.h"
#include "learn/ResNet.h"
#include "learn/TorchIo.h"
#include "learn/TorchThreads.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <torch/torch.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <thread>

namespace navbench::learn {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestFile = "model.json";
constexpr const char* kKind = "latent_encoder";

int hardwareThreads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

/// The RGB planes of a batch (a copy: count x 3 x H x W).
torch::Tensor rgbOf(const ImageBatch& b) {
  const torch::Tensor x = torch::from_blob(const_cast<float*>(b.rgbd.data()),
                                           {static_cast<int64_t>(b.count()), 4, b.height, b.width});
  return x.slice(1, 0, 3).contiguous();
}

class TorchLatentEncoder final : public LatentEncoder {
 public:
  TorchLatentEncoder(const LatentEncoderManifest& m, const std::string& name, const fs::path& dir)
      : width_(m.width), height_(m.height) {
    if (name == "random_init") {
      torch::manual_seed(m.seed + 7);
      random_ = ResNet18(ResNetConfig{3, m.resnet_width, 0});
      random_->eval();
      dimension_ = random_->outputSize();
      return;
    }
    ContrastiveConfig c;
    c.encoder = ResNetConfig{3, m.resnet_width, 0};
    c.hidden = m.hidden;
    c.dimension = m.dimension;
    c.predictor = m.predictor;
    net_ = ContrastiveNet(c);
    loadModule(*net_, dir / "encoder.pt");
    net_->eval();
    dimension_ = m.dimension;
  }
  int dimension() const override { return dimension_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  void encode(const ImageBatch& b, std::vector<float>& out) override {
    if (b.width != width_ || b.height != height_)
      fail("encoder: frames are {}x{}, the model reads {}x{}", b.width, b.height, width_, height_);
    torch::NoGradGuard no_grad;
    const torch::Tensor x = rgbOf(b);
    torch::Tensor f = net_ ? net_->feature(x)
                           : torch::nn::functional::normalize(random_->forward(x),
                                                              torch::nn::functional::NormalizeFuncOptions().dim(1));
    f = f.contiguous();
    out.assign(f.data_ptr<float>(), f.data_ptr<float>() + f.numel());
  }

 private:
  int width_, height_, dimension_ = 0;
  ContrastiveNet net_{nullptr};
  ResNet18 random_{nullptr};
};

}  // namespace

void writeLatentEncoderManifest(const std::string& dir, const LatentEncoderManifest& m) {
  nlohmann::ordered_json j;
  j["kind"] = kKind;
  j["format"] = 1;
  j["arch"] = "resnet18 + projector (+ predictor)";
  j["input"] = {m.width, m.height};
  j["resnet_width"] = m.resnet_width;
  j["hidden"] = m.hidden;
  j["dimension"] = m.dimension;
  j["predictor"] = m.predictor;
  j["seed"] = m.seed;
  writeFileAtomic((fs::path(dir) / kManifestFile).string(), j.dump(2) + "\n");
}

LatentEncoderManifest readLatentEncoderManifest(const std::string& dir) {
  const fs::path path = fs::path(dir) / kManifestFile;
  if (!fs::exists(path))
    fail("'{}' is missing: an encoder directory holds encoder.pt and its manifest (an HLM trained before "
         "encoders had manifests: `navbench train hlm --resume --out MODEL_DIR` writes it)",
         path.string());
  const nlohmann::json j = readJson(path);
  LatentEncoderManifest m;
  try {
    if (j.value("kind", std::string()) != kKind)
      fail("'{}': kind '{}' is not a latent encoder's manifest", path.string(), j.value("kind", std::string()));
    const auto count = [&](const char* key, int lo, int hi) {
      const nlohmann::json& v = j.at(key);
      if (!v.is_number_integer() || v.get<int64_t>() < lo || v.get<int64_t>() > hi)
        fail("'{}': field '{}' = {}: not an integer in [{}, {}]", path.string(), key, v.dump(), lo, hi);
      return static_cast<int>(v.get<int64_t>());
    };
    const nlohmann::json& input = j.at("input");
    if (!input.is_array() || input.size() != 2) fail("'{}': field 'input' is not [width, height]", path.string());
    const auto side = [&](size_t i) {
      const nlohmann::json& v = input[i];
      if (!v.is_number_integer() || v.get<int64_t>() < 8 || v.get<int64_t>() > 4096)
        fail("'{}': field 'input[{}]' = {}: not an integer in [8, 4096]", path.string(), i, v.dump());
      return static_cast<int>(v.get<int64_t>());
    };
    m.width = side(0);
    m.height = side(1);
    m.resnet_width = count("resnet_width", 1, 1024);
    m.hidden = count("hidden", 1, 1 << 16);
    m.dimension = count("dimension", 1, 1 << 16);
    if (!j.at("predictor").is_boolean()) fail("'{}': field 'predictor' is not true or false", path.string());
    m.predictor = j.at("predictor").get<bool>();
    if (!j.at("seed").is_number_unsigned()) fail("'{}': field 'seed' is not an unsigned integer", path.string());
    m.seed = j.at("seed").get<uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    fail("'{}': {}", path.string(), e.what());
  }
  return m;
}

std::unique_ptr<LatentEncoder> loadLatentEncoder(const std::string& model_dir, const std::string& name, int threads) {
  if (name != "smog" && name != "moco" && name != "random_init")
    fail("unknown encoder '{}' (expected smog, moco or random_init)", name);
  configureTorchThreads(threads > 0 ? threads : hardwareThreads());
  const fs::path dir = fs::path(model_dir) / (name == "random_init" ? "smog" : name);
  if (name == "moco" && !fs::exists(dir / "encoder.pt"))
    fail("'{}' has no MoCo encoder: train it with `navbench train hlm --baselines`", model_dir);
  return std::make_unique<TorchLatentEncoder>(readLatentEncoderManifest(dir.string()), name, dir);
}

std::vector<float> encodeAll(const BatchSource& source, LatentEncoder& encoder, size_t batch, int workers,
                             const char* stage) {
  const size_t n = source.size(), dim = static_cast<size_t>(encoder.dimension());
  std::vector<std::vector<size_t>> batches = splitBatches(sampleOrder(n), batch);
  const std::unique_ptr<BatchStream> stream = source.stream(std::move(batches), encoder.width(), encoder.height(),
                                                            std::max(1, workers));
  ImageBatch b;
  std::vector<float> out(n * dim), f;
  size_t done = 0;
  const auto t0 = Clock::now();
  while (stream->next(b)) {
    encoder.encode(b, f);
    for (size_t k = 0; k < b.count(); ++k) std::memcpy(&out[b.samples[k] * dim], &f[k * dim], dim * sizeof(float));
    done += b.count();
    stageProgress(stage, done, n, t0);
  }
  return out;
}

std::vector<float> encodeAllCached(const BatchSource& source, LatentEncoder& encoder, const std::string& cache,
                                   int workers, const char* stage) {
  const size_t n = source.size() * static_cast<size_t>(encoder.dimension());
  if (fs::exists(cache)) return readFloats(cache, n);
  std::vector<float> out = encodeAll(source, encoder, 64, workers, stage);
  writeFloats(cache, out);
  return out;
}

std::vector<float> encodeFrames(LatentEncoder& encoder, const std::vector<const cv::Mat*>& rgb, const char* who) {
  ImageBatch b;
  b.width = encoder.width();
  b.height = encoder.height();
  const size_t plane = static_cast<size_t>(b.width) * static_cast<size_t>(b.height);
  b.samples.resize(rgb.size());
  b.rgbd.assign(rgb.size() * 4 * plane, 0.0f);
  cv::Mat small;
  for (size_t k = 0; k < rgb.size(); ++k) {
    if (rgb[k]->type() != CV_8UC3) fail("{}: expected a CV_8UC3 RGB frame", who);
    cv::resize(*rgb[k], small, cv::Size(b.width, b.height), 0, 0, cv::INTER_AREA);
    for (int y = 0; y < b.height; ++y) {
      const cv::Vec3b* row = small.ptr<cv::Vec3b>(y);
      for (int x = 0; x < b.width; ++x)
        for (int c = 0; c < 3; ++c)
          b.rgbd[k * 4 * plane + static_cast<size_t>(c) * plane + static_cast<size_t>(y * b.width + x)] =
              static_cast<float>(row[x][c]) / 255.0f;
    }
  }
  std::vector<float> out;
  encoder.encode(b, out);
  return out;
}

}  // namespace navbench::learn
