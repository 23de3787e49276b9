// The DD-PPO agent: per step, for every episode of a worker's batch at once,
// the shared CNN encodes the frames, then one GRU step gives the actor's
// logits. Actions are sampled with a generator seeded by the episode (as
// Habitat evaluates), or the most likely one with `sample: false`.
#include "agents/ddppo/DdppoConfig.h"
#include "agents/ddppo/DdppoNet.h"
#include "core/Error.h"
#include "core/FileHash.h"
#include "learn/TorchIo.h"
#include "learn/TorchThreads.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <filesystem>

namespace navbench::ddppo {

namespace fs = std::filesystem;

namespace {

class DdppoModel;

class DdppoState final : public agents::Agent {
 public:
  explicit DdppoState(const DdppoModel& m) : model(m) {}
  void reset(const agents::EpisodeStart& start) override;
  sim::Action act(const agents::StepObservation& obs) override;

  const DdppoModel& model;
  torch::Tensor goal;  // 1 x E
  torch::Tensor h;     // 1 x hidden
  int64_t previous = kStartToken;
  at::Generator rng;
};

class DdppoModel final : public agents::AgentModel {
 public:
  explicit DdppoModel(const DdppoOptions& o) : sample(o.sample) {
    learn::configureTorchThreads(o.torch_threads);
    const DdppoManifest m = readDdppoManifest(o.model);
    const fs::path weights = fs::path(o.model).parent_path() / "policy.pt";
    if (!fs::exists(weights)) fail("'{}': its weights '{}' are missing", o.model, weights.string());
    const std::string hash = fileFnv1aHex(weights.string());
    if (hash != m.weights_fnv1a64)
      fail("'{}': '{}' has hash {}, the manifest says {}", o.model, weights.string(), hash, m.weights_fnv1a64);
    shape = m.shape;
    net = DdppoNet(shape);
    learn::loadModule(*net, weights);
    net->eval();
  }

  std::unique_ptr<agents::Agent> newAgent() const override { return std::make_unique<DdppoState>(*this); }

  /// Packed frames of `rgb`/`depth` pairs, N x 4 x S x S.
  torch::Tensor pack(const std::vector<std::pair<const cv::Mat*, const cv::Mat*>>& frames) const {
    const int64_t s = shape.size;
    torch::Tensor t = torch::empty({static_cast<int64_t>(frames.size()), 4, s, s}, torch::kUInt8);
    for (size_t i = 0; i < frames.size(); ++i)
      packFrame(*frames[i].first, *frames[i].second, shape.size, t[static_cast<int64_t>(i)].data_ptr<uint8_t>());
    return t;
  }

  void actBatch(const std::vector<agents::Agent*>& agents, const std::vector<agents::StepObservation>& obs,
                std::vector<sim::Action>& actions, std::vector<std::string>& errors) const override {
    c10::InferenceMode inference;
    std::vector<size_t> ok;
    std::vector<std::pair<const cv::Mat*, const cv::Mat*>> frames;
    for (size_t i = 0; i < agents.size(); ++i) {
      if (obs[i].rgb.empty() || obs[i].depth.empty()) {
        errors[i] = "ddppo reads RGB and depth; the observation lacks one";
        continue;
      }
      frames.emplace_back(&obs[i].rgb, &obs[i].depth);
      ok.push_back(i);
    }
    if (ok.empty()) return;
    std::vector<torch::Tensor> goals, hs;
    torch::Tensor prev = torch::empty({static_cast<int64_t>(ok.size())}, torch::kInt64);
    for (size_t k = 0; k < ok.size(); ++k) {
      auto& s = static_cast<DdppoState&>(*agents[ok[k]]);
      goals.push_back(s.goal);
      hs.push_back(s.h);
      prev[static_cast<int64_t>(k)] = s.previous;
    }
    torch::Tensor h = torch::cat(hs);
    auto [logits, value] = net->step(net->encode(pack(frames)), torch::cat(goals), prev, h);
    const torch::Tensor probs = torch::softmax(logits, 1);
    for (size_t k = 0; k < ok.size(); ++k) {
      auto& s = static_cast<DdppoState&>(*agents[ok[k]]);
      const int64_t kk = static_cast<int64_t>(k);
      const int64_t a = sample ? torch::multinomial(probs[kk], 1, false, s.rng).item<int64_t>()
                               : probs[kk].argmax().item<int64_t>();
      s.h = h.slice(0, kk, kk + 1).clone();
      s.previous = 1 + a;
      actions[ok[k]] = toAction(a);
    }
  }

  bool sample;
  PolicyShape shape;
  mutable DdppoNet net{nullptr};  // eval-mode forward changes nothing: safe from many workers
};

void DdppoState::reset(const agents::EpisodeStart& start) {
  c10::InferenceMode inference;
  if (start.goal.rgb.empty() || start.goal.depth.empty()) fail("ddppo reads the goal's RGB and depth");
  goal = model.net->encode(model.pack({{&start.goal.rgb, &start.goal.depth}}));
  h = torch::zeros({1, model.shape.hidden});
  previous = kStartToken;
  rng = at::make_generator<at::CPUGeneratorImpl>(start.seed);
}

sim::Action DdppoState::act(const agents::StepObservation& obs) {
  std::vector<sim::Action> actions(1);
  std::vector<std::string> errors(1);
  model.actBatch({this}, {obs}, actions, errors);
  if (!errors[0].empty()) fail("{}", errors[0]);
  return actions[0];
}

}  // namespace

std::shared_ptr<const agents::AgentModel> loadDdppoModel(const DdppoOptions& options) {
  return std::make_shared<const DdppoModel>(options);
}

}  // namespace navbench::ddppo
