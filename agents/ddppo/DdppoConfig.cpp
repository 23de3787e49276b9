#include "agents/ddppo/DdppoConfig.h"

#include "core/Error.h"
#include "core/Json.h"
#include "core/Protocol.h"

#include <cmath>

namespace navbench::ddppo {

double squareCropHfov(int width, int height, double hfov_deg) {
  const double half = hfov_deg * M_PI / 360.0;
  return 2.0 * std::atan(std::tan(half) * height / width) * 180.0 / M_PI;
}

DdppoPreset ddppoPreset(const std::string& name) {
  DdppoPreset p;
  p.name = name;
  p.shape.hfov_deg = squareCropHfov(kProtocol.width, kProtocol.height, kProtocol.hfov_deg);
  if (name == "quick") {
    p.shape.size = 32;
    p.shape.cnn_channels = 16;
    p.shape.embedding = 64;
    p.shape.hidden = 64;
    p.num_envs = 4;
    p.rollout = 32;
    p.ppo_epochs = 4;
    p.lr = 5e-4;
    p.steps = 20'000;
    p.eval_every = 10'000;
    p.checkpoint_every = 5'000;
  } else if (name == "cpu") {
    // 64 x 64: the 2-core budget (bench ddppo: 128 x 128 trains at under
    // half the rate). 16 envs x 64 steps (Habitat's rollout length) update on
    // the same 1,024 steps as 8 x 128 and train 20-30% faster: the update's
    // GRU unrolls half as far.
    p.shape.size = 64;
    p.num_envs = 16;
    p.rollout = 64;
  } else if (name == "paper") {
    // Habitat's DD-PPO ImageNav: 64-step rollouts, 4 envs a worker (its
    // ResNet-50, LSTM 512 and 256x256 frames are not reproduced).
    p.shape.size = 128;
    p.shape.hidden = 512;
    p.num_envs = 4;
    p.rollout = 64;
    p.max_steps = 1000;
    p.steps = 100'000'000;
    p.eval_every = 5'000'000;
    p.checkpoint_every = 1'000'000;
  } else {
    fail("unknown DD-PPO preset '{}' (quick, cpu or paper)", name);
  }
  return p;
}

nlohmann::json policyShapeJson(const PolicyShape& s) {
  return {{"size", s.size}, {"cnn_channels", s.cnn_channels}, {"embedding", s.embedding}, {"hidden", s.hidden},
          {"hfov_deg", s.hfov_deg}};
}

nlohmann::json ddppoPresetJson(const DdppoPreset& p) {
  return {{"preset", p.name},
          {"shape", policyShapeJson(p.shape)},
          {"num_envs", p.num_envs},
          {"rollout", p.rollout},
          {"ppo_epochs", p.ppo_epochs},
          {"minibatches", p.minibatches},
          {"lr", p.lr},
          {"clip", p.clip},
          {"gamma", p.gamma},
          {"lambda", p.lambda},
          {"value_coef", p.value_coef},
          {"entropy_coef", p.entropy_coef},
          {"max_grad_norm", p.max_grad_norm},
          {"max_steps", p.max_steps},
          {"slack", p.slack},
          {"success_reward", p.success_reward},
          {"steps", p.steps},
          {"eval_every", p.eval_every},
          {"checkpoint_every", p.checkpoint_every},
          {"episodes_per_scene", p.episodes_per_scene}};
}

DdppoManifest readDdppoManifest(const std::string& path) {
  const JsonDoc doc = readJsonFile(path);
  const JsonField root = doc.root();
  if (root.at("kind").asString() != "ddppo") root.at("kind").fail("is not \"ddppo\"");
  DdppoManifest m;
  const JsonField shape = root.at("shape");
  m.shape.size = shape.at("size").asInt(8, 1024);
  m.shape.cnn_channels = shape.at("cnn_channels").asInt(1, 1024);
  m.shape.embedding = shape.at("embedding").asInt(1, 1 << 14);
  m.shape.hidden = shape.at("hidden").asInt(1, 1 << 14);
  m.shape.hfov_deg = shape.at("hfov_deg").asDouble();
  if (!(m.shape.hfov_deg > 0.0 && m.shape.hfov_deg < 180.0)) shape.at("hfov_deg").fail("is outside (0, 180)");
  m.weights_fnv1a64 = root.at("weights_fnv1a64").asString();
  m.steps_trained = root.at("steps_trained").asInt(0, 1 << 30);
  return m;
}

agents::AgentInfo describeDdppoAgent(std::function<std::shared_ptr<const agents::AgentModel>(const DdppoOptions&)> load,
                                     std::string default_model) {
  agents::AgentInfo info;
  info.name = "ddppo";
  info.summary = "DD-PPO: CNN + GRU policy trained with PPO in the train homes (Habitat's ImageNav reward)";
  info.sensors = {true, true};
  info.default_model = default_model;
  info.model_kind = "ddppo";
  info.configure = [load, default_model](agents::AgentOptions& o) {
    DdppoOptions d;
    d.model = o.getModelFile("model", default_model);
    d.torch_threads = static_cast<int>(o.getInt("torch_threads", 1));
    if (d.torch_threads < 1) fail("{}: option 'torch_threads' must be at least 1, got {}", o.source(), d.torch_threads);
    d.sample = o.getBool("sample", true);
    return agents::ModelLoader([load, d] { return load(d); });
  };
  return info;
}

}  // namespace navbench::ddppo
