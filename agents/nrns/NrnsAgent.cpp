// The NRNS agent: the decision loop (NrnsPolicy.h) on the trained networks
// (NrnsNetworks.h) and the frozen encoder its model names. Poses come from
// the pose sensor (NRNS reads odometry); nrns+navmesh also asks the episode's
// navigable floor whether each ghost can be walked to, as NRNS's code does.
// Deterministic: dropout off, no sampling.
#include "agents/nrns/NrnsConfig.h"
#include "agents/nrns/NrnsNetworks.h"

#include "core/Error.h"
#include "core/FileHash.h"
#include "learn/LatentEncoder.h"
#include "learn/TorchIo.h"
#include "learn/TorchThreads.h"

#include <torch/torch.h>

#include <cmath>
#include <filesystem>

namespace navbench::nrns {

namespace fs = std::filesystem;

namespace {

/// NRNS's navmesh test of a ghost (testPoint): the walk to it is at most
/// this many times the straight line.
constexpr double kNavmeshRatio = 1.2;

class NrnsModel final : public agents::AgentModel {
 public:
  explicit NrnsModel(const NrnsOptions& o) : options(o) {
    learn::configureTorchThreads(o.torch_threads);
    const fs::path dir = fs::path(o.model).parent_path();
    manifest = readNrnsManifest(o.model);
    const fs::path weights = dir / manifest.encoder_hlm / "smog" / "encoder.pt";
    if (!fs::exists(weights)) fail("'{}': its encoder '{}' is missing", o.model, weights.string());
    const std::string hash = fileFnv1aHex(weights.string());
    if (hash != manifest.encoder_weights_fnv1a64)
      fail("'{}': encoder '{}' has hash {}, the model was trained with {}", o.model, weights.string(), hash,
           manifest.encoder_weights_fnv1a64);
    encoder = learn::loadLatentEncoder((dir / manifest.encoder_hlm).string(), "smog", o.torch_threads);
    if (manifest.feature_dim != encoder->dimension())
      fail("'{}': feature_dim {} but the encoder gives {}", o.model, manifest.feature_dim, encoder->dimension());
    const fs::path nets_file = dir / "nets.pt";
    if (!fs::exists(nets_file)) fail("'{}': its networks '{}' are missing", o.model, nets_file.string());
    const std::string nets_hash = fileFnv1aHex(nets_file.string());
    if (nets_hash != manifest.weights_fnv1a64)
      fail("'{}': '{}' has hash {}, the manifest says {}", o.model, nets_file.string(), nets_hash,
           manifest.weights_fnv1a64);
    nets = NrnsNetworks(manifest.feature_dim, manifest.hidden);
    learn::loadModule(*nets, nets_file);
    nets->eval();
  }

  std::unique_ptr<agents::Agent> newAgent() const override;

  NrnsOptions options;
  NrnsManifest manifest;
  std::unique_ptr<learn::LatentEncoder> encoder;
  mutable NrnsNetworks nets{nullptr};  // eval-mode forward changes nothing: safe from many workers
};

/// The policy's view of the model's networks.
class ModelNets final : public NrnsNets {
 public:
  explicit ModelNets(const NrnsModel& m) : m_(m) {}

  std::vector<float> encode(const cv::Mat& rgb) override {
    c10::InferenceMode inference;
    return learn::encodeFrames(*m_.encoder, {&rgb}, "nrns");
  }

  float switchProbability(const std::vector<float>& current, const std::vector<float>& goal) override {
    c10::InferenceMode inference;
    return torch::sigmoid(m_.nets->switch_head->forward(row(current), row(goal)).switch_logit).item<float>();
  }

  std::pair<float, float> goalEstimate(const std::vector<float>& current, const std::vector<float>& goal) override {
    c10::InferenceMode inference;
    const torch::Tensor out = m_.nets->goal_head->forward(row(current), row(goal));
    return {std::max(0.0f, out[0][0].item<float>()), out[0][1].item<float>()};
  }

  std::vector<float> ghostScores(const TopoGraph& graph, const std::vector<float>& goal) override {
    c10::InferenceMode inference;
    std::vector<float> scores(graph.ghosts().size(), 0.0f);
    const GraphTensors g = graphTensors(graph, m_.manifest.ghost_feature);
    if (g.ghost_of_node.empty()) return scores;
    const GraphInput in = graphInput(g);
    const torch::Tensor s = m_.nets->gcn->forward(in.x, in.edges, in.edge_attr, row(goal).squeeze(0)).contiguous();
    const float* p = s.data_ptr<float>();
    for (size_t k = 0; k < g.ghost_of_node.size(); ++k) scores[g.ghost_of_node[k]] = p[g.explored + k];
    return scores;
  }

 private:
  static torch::Tensor row(const std::vector<float>& v) {
    return torch::from_blob(const_cast<float*>(v.data()), {1, static_cast<int64_t>(v.size())}, torch::kFloat);
  }
  const NrnsModel& m_;
};

class NrnsState final : public agents::Agent {
 public:
  explicit NrnsState(const NrnsModel& model) : model_(model) {}

  void reset(const agents::EpisodeStart& start) override {
    if (!start.pose) fail("nrns needs the pose sensor (the evaluator gives it to uses_pose agents)");
    pose_ = start.pose;
    NrnsPolicyConfig c = model_.manifest.policy;
    c.switch_threshold = model_.options.switch_threshold;
    const Protocol& p = start.protocol;
    c.forward_step_m = p.forward_step_m;
    c.turn_deg = p.turn_deg;
    c.ego.camera_height_m = c.local.camera_height_m = p.camera_height_m;
    c.ego.camera.hfov_deg = c.local.camera.hfov_deg = p.hfov_deg;
    policy_ = std::make_unique<NrnsPolicy>(std::make_shared<ModelNets>(model_), c);
    if (model_.options.ghost_validity == GhostValidity::Navmesh) {
      agents::PrivilegedInfo* truth = start.privileged;
      if (!truth) fail("nrns+navmesh needs privileged information; none was given");
      // The ghost's place seen from the true pose (the decision's pose may be noisy odometry).
      policy_->setGhostCheck([truth](const Ghost& g) {
        const sim::Pose at = truth->pose();
        return truth->geodesicBetween(at.position, pointAt(at, g.angle_rad, g.distance_m)) <=
               kNavmeshRatio * g.distance_m;
      });
    }
    policy_->reset(start.goal.rgb);
  }

  sim::Action act(const agents::StepObservation& obs) override {
    return policy_->act(obs.rgb, obs.depth, pose_->pose(), obs.collided);
  }

 private:
  const NrnsModel& model_;
  const agents::PoseSensor* pose_ = nullptr;
  std::unique_ptr<NrnsPolicy> policy_;
};

std::unique_ptr<agents::Agent> NrnsModel::newAgent() const { return std::make_unique<NrnsState>(*this); }

}  // namespace

std::shared_ptr<const agents::AgentModel> loadNrnsModel(const NrnsOptions& options) {
  return std::make_shared<const NrnsModel>(options);
}

}  // namespace navbench::nrns
