#include "agents/nrns/NrnsConfig.h"

#include "core/Error.h"
#include "core/Json.h"

namespace navbench::nrns {

NrnsPreset nrnsPreset(const std::string& name) {
  NrnsPreset p;
  p.name = name;
  if (name == "quick") {
    p.epochs = 2;
    p.batch = 16;
  } else if (name == "cpu") {
    p.epochs = 10;
    p.batch = 64;
  } else if (name == "paper") {
    // NRNS's GCN: Adam 1e-4, batch 8 graphs, 30 epochs (its heads: batch 100).
    p.epochs = 30;
    p.batch = 8;
    p.lr = 1e-4;
  } else {
    fail("unknown NRNS preset '{}' (quick, cpu or paper)", name);
  }
  return p;
}

nlohmann::json nrnsPresetJson(const NrnsPreset& p) {
  return {{"preset", p.name},       {"epochs", p.epochs},         {"batch", p.batch},
          {"lr", p.lr},             {"weight_decay", p.weight_decay}, {"hidden", p.hidden},
          {"node_every", p.node_every}, {"pair_every", p.pair_every}, {"pairs", p.pairs}};
}

GhostValidity parseGhostValidity(const std::string& name) {
  if (name == "depth") return GhostValidity::Depth;
  if (name == "navmesh") return GhostValidity::Navmesh;
  fail("unknown ghost_validity '{}' (depth, or navmesh for the privileged nrns+navmesh)", name);
}

const char* ghostValidityName(GhostValidity v) { return v == GhostValidity::Depth ? "depth" : "navmesh"; }

nlohmann::json nrnsPolicyJson(const NrnsPolicyConfig& c) {
  return {{"switch_threshold", c.switch_threshold},
          {"last_mile_steps", c.last_mile_steps},
          {"backtrack_steps", c.backtrack_steps}};
}

NrnsManifest readNrnsManifest(const std::string& path) {
  const JsonDoc doc = readJsonFile(path);
  const JsonField root = doc.root();
  if (root.at("kind").asString() != "nrns") root.at("kind").fail("is not \"nrns\"");
  NrnsManifest m;
  const JsonField config = root.at("config");
  m.feature_dim = config.at("feature_dim").asInt(1, 1 << 16);
  m.hidden = config.at("preset").at("hidden").asInt(1, 1 << 14);
  m.ghost_feature = static_cast<float>(config.at("ghost_feature").asDouble());
  const JsonField policy = root.at("policy");
  m.policy.switch_threshold = static_cast<float>(policy.at("switch_threshold").asDouble());
  if (!(m.policy.switch_threshold >= 0.0f && m.policy.switch_threshold <= 1.0f))
    policy.at("switch_threshold").fail("is outside [0, 1]");
  m.policy.last_mile_steps = policy.at("last_mile_steps").asInt(0, 500);
  m.policy.backtrack_steps = policy.at("backtrack_steps").asInt(0, 500);
  const JsonField encoder = root.at("encoder");
  m.encoder_hlm = encoder.at("hlm").asString();
  m.encoder_weights_fnv1a64 = encoder.at("weights_fnv1a64").asString();
  m.weights_fnv1a64 = root.at("weights_fnv1a64").asString();
  return m;
}

agents::AgentInfo describeNrnsAgent(GhostValidity validity,
                                    std::function<std::shared_ptr<const agents::AgentModel>(const NrnsOptions&)> load,
                                    std::string default_model) {
  agents::AgentInfo info;
  const bool navmesh = validity == GhostValidity::Navmesh;
  info.name = navmesh ? "nrns+navmesh" : "nrns";
  info.summary = navmesh ? "NRNS with its code's navmesh check of ghost validity (privileged: ground truth)"
                         : "NRNS: topological graph of explored and ghost nodes, distance GCN, switch and goal heads "
                           "(trained; reads pose)";
  info.privileged = navmesh;
  info.uses_pose = true;
  info.sensors = {true, true};
  info.default_model = default_model;
  info.model_kind = "nrns";
  info.configure = [validity, navmesh, load, default_model, name = info.name](agents::AgentOptions& o) {
    NrnsOptions n;
    n.model = o.getModelFile("model", default_model);
    n.torch_threads = static_cast<int>(o.getInt("torch_threads", 1));
    if (n.torch_threads < 1) fail("{}: option 'torch_threads' must be at least 1, got {}", o.source(), n.torch_threads);
    // Tuned on validation episodes in train homes, never on test homes.
    const double threshold = o.getDouble("switch_threshold", readNrnsManifest(n.model).policy.switch_threshold);
    if (!(threshold >= 0.0 && threshold <= 1.0))
      fail("{}: option 'switch_threshold' must lie in [0, 1], got {}", o.source(), threshold);
    n.switch_threshold = static_cast<float>(threshold);
    const std::string v = o.getString("ghost_validity", ghostValidityName(validity));
    try {
      n.ghost_validity = parseGhostValidity(v);
    } catch (const Error& e) {
      fail("{}: option 'ghost_validity': {}", o.source(), e.what());
    }
    if (n.ghost_validity != validity)
      fail("{}: option 'ghost_validity' of {} must be '{}'{}", o.source(), name, ghostValidityName(validity),
           navmesh ? "" : " (the navmesh check reads ground truth: use the privileged agent nrns+navmesh)");
    return agents::ModelLoader([load, n] { return load(n); });
  };
  return info;
}

}  // namespace navbench::nrns
