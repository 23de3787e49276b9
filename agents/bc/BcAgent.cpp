// The BC agents' model and per-episode state (BcConfig.h). Each step, for
// every episode of a worker's batch at once: the frozen encoder's features
// of the frames, then one GRU step (bc_gru) or the metric map's update and
// the MLP (bc_metric_map); the action is the argmax. Deterministic: no
// sampling, dropout off.
#include "agents/bc/BcConfig.h"
#include "agents/bc/BcManifest.h"
#include "agents/bc/BcNets.h"
#include "learn/LatentEncoder.h"
#include "learn/TorchIo.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "learn/TorchThreads.h"

#include <torch/torch.h>

#include <filesystem>
#include <optional>

namespace navbench::bc {

namespace fs = std::filesystem;

namespace {

class BcModel;

class BcState final : public agents::Agent {
 public:
  explicit BcState(const BcModel& model);
  void reset(const agents::EpisodeStart& start) override;
  sim::Action act(const agents::StepObservation& obs) override;

  const BcModel& model;
  std::vector<float> goal;  // feature
  torch::Tensor h;          // GRU state, 2 x 1 x hidden
  int64_t previous = kStartToken;
  std::optional<MetricMap> map;
  const agents::PoseSensor* pose = nullptr;
};

class BcModel final : public agents::AgentModel {
 public:
  explicit BcModel(const BcOptions& o) : kind(o.kind) {
    learn::configureTorchThreads(o.torch_threads);
    const fs::path dir = fs::path(o.model).parent_path();
    const BcManifest m = readBcManifest(o.model);
    if (m.kind != kind) fail("'{}' is a {} model, not {}", o.model, bcKindName(m.kind), bcKindName(kind));
    preset = m.preset;
    if (m.map) map_config = *m.map;
    const fs::path hlm = dir / m.encoder_hlm;
    const fs::path weights = hlm / "smog" / "encoder.pt";
    if (!fs::exists(weights)) fail("'{}': its encoder '{}' is missing", o.model, weights.string());
    const std::string hash = fileFnv1aHex(weights.string());
    if (hash != m.encoder_weights_fnv1a64)
      fail("'{}': encoder '{}' has hash {}, the model was trained with {}", o.model, weights.string(), hash,
           m.encoder_weights_fnv1a64);
    encoder = learn::loadLatentEncoder(hlm.string(), "smog", o.torch_threads);
    if (m.feature_dim != encoder->dimension())
      fail("'{}': feature_dim {} but the encoder gives {}", o.model, m.feature_dim, encoder->dimension());
    if (kind == BcKind::Gru) {
      gru = BcGruNet(encoder->dimension(), preset.hidden);
      learn::loadModule(*gru, dir / "net.pt");
      gru->eval();
    } else {
      mapnet = BcMapNet(encoder->dimension(), preset.map_width, preset.hidden);
      learn::loadModule(*mapnet, dir / "net.pt");
      mapnet->eval();
    }
  }

  std::unique_ptr<agents::Agent> newAgent() const override { return std::make_unique<BcState>(*this); }

  std::vector<float> features(const std::vector<const cv::Mat*>& rgb) const {
    return learn::encodeFrames(*encoder, rgb, bcKindName(kind));
  }

  void actBatch(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
                std::vector<sim::Action>& actions, std::vector<std::string>& errors) const override {
    c10::InferenceMode inference;
    std::vector<size_t> ok;
    std::vector<const cv::Mat*> frames;
    const size_t cells = static_cast<size_t>(map_config.size) * static_cast<size_t>(map_config.size);
    std::vector<uint8_t> maps;
    for (size_t i = 0; i < agents.size(); ++i) {
      auto& s = static_cast<BcState&>(*agents[i]);
      try {
        if (kind == BcKind::MetricMap) {
          if (!s.pose) fail("bc_metric_map needs the pose sensor (the evaluator gives it to uses_pose agents)");
          const sim::Pose p = s.pose->pose();
          s.map->add(obs[i].depth, p);
          maps.resize(maps.size() + cells);
          s.map->egocentric(p, maps.data() + maps.size() - cells);
        }
        frames.push_back(&obs[i].rgb);
        ok.push_back(i);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
    if (ok.empty()) return;
    const int64_t n = static_cast<int64_t>(ok.size()), dim = encoder->dimension();
    std::vector<float> f = features(frames);
    const torch::Tensor x = torch::from_blob(f.data(), {n, dim});
    torch::Tensor g = torch::empty({n, dim}), prev = torch::empty({n}, torch::kInt64);
    for (int64_t k = 0; k < n; ++k) {
      auto& s = static_cast<BcState&>(*agents[ok[static_cast<size_t>(k)]]);
      std::memcpy(g[k].data_ptr<float>(), s.goal.data(), static_cast<size_t>(dim) * sizeof(float));
      prev[k] = s.previous;
    }
    torch::Tensor logits;
    if (kind == BcKind::Gru) {
      std::vector<torch::Tensor> hs;
      for (size_t i : ok) hs.push_back(static_cast<BcState&>(*agents[i]).h);
      torch::Tensor h = torch::cat(hs, 1);
      logits = gru->forward(x.unsqueeze(1), g, prev.unsqueeze(1), h).squeeze(1);
      for (int64_t k = 0; k < n; ++k) static_cast<BcState&>(*agents[ok[static_cast<size_t>(k)]]).h = h.slice(1, k, k + 1).clone();
    } else {
      logits = mapnet->forward(mapChannels(maps.data(), n, map_config.size), x, g, prev);
    }
    const torch::Tensor best = logits.argmax(1);
    for (int64_t k = 0; k < n; ++k) {
      const int c = static_cast<int>(best[k].item<int64_t>());
      auto& s = static_cast<BcState&>(*agents[ok[static_cast<size_t>(k)]]);
      s.previous = 1 + c;
      actions[ok[static_cast<size_t>(k)]] = c == kForward ? sim::Action::MoveForward
                                            : c == kLeft  ? sim::Action::TurnLeft
                                            : c == kRight ? sim::Action::TurnRight
                                                          : sim::Action::Stop;
    }
  }

  BcKind kind;
  BcPreset preset;
  MetricMapConfig map_config;
  std::unique_ptr<learn::LatentEncoder> encoder;
  mutable BcGruNet gru{nullptr};  // eval-mode forward changes nothing: safe from many workers
  mutable BcMapNet mapnet{nullptr};
};

BcState::BcState(const BcModel& m) : model(m) {
  if (m.kind == BcKind::MetricMap) map.emplace(m.map_config);
}

void BcState::reset(const agents::EpisodeStart& start) {
  c10::InferenceMode inference;
  goal = model.features({&start.goal.rgb});
  h = torch::zeros({2, 1, model.preset.hidden});
  previous = kStartToken;
  pose = start.pose;
  if (map) map->reset(start.protocol);
}

sim::Action BcState::act(const agents::StepObservation& obs) {
  std::vector<sim::Action> actions(1);
  std::vector<std::string> errors(1);
  model.actBatch({this}, {obs}, actions, errors);
  if (!errors[0].empty()) fail("{}", errors[0]);
  return actions[0];
}

}  // namespace

std::shared_ptr<const agents::AgentModel> loadBcModel(const BcOptions& options) {
  return std::make_shared<const BcModel>(options);
}

}  // namespace navbench::bc
