#include "agents/bc/BcConfig.h"

#include "core/Error.h"
#include "core/Json.h"

namespace navbench::bc {

const char* bcKindName(BcKind kind) { return kind == BcKind::Gru ? "bc_gru" : "bc_metric_map"; }

BcKind parseBcKind(const std::string& name) {
  if (name == "bc_gru") return BcKind::Gru;
  if (name == "bc_metric_map") return BcKind::MetricMap;
  fail("unknown behaviour-cloning agent '{}' (expected bc_gru or bc_metric_map)", name);
}

BcPreset bcPreset(const std::string& name, BcKind kind) {
  BcPreset p;
  p.name = name;
  const bool gru = kind == BcKind::Gru;
  if (name == "quick") {
    p.epochs = gru ? 60 : 15;
    p.batch = gru ? 4 : 16;
  } else if (name == "cpu") {
    p.epochs = gru ? 15 : 4;
    p.batch = gru ? 16 : 32;
    p.max_trajectories = gru ? 0 : 1000;
  } else if (name == "paper") {
    p.epochs = gru ? 100 : 20;
    p.batch = gru ? 32 : 64;
    p.lr = 1e-4;
    p.map_width = 64;
  } else {
    fail("unknown BC preset '{}' (expected quick, cpu or paper)", name);
  }
  return p;
}

nlohmann::json bcPresetJson(const BcPreset& p) {
  return {{"preset", p.name}, {"epochs", p.epochs}, {"batch", p.batch},
          {"lr", p.lr},       {"hidden", p.hidden}, {"map_width", p.map_width}, {"max_trajectories", p.max_trajectories}};
}

BcPreset bcPresetFromJson(const nlohmann::json& j) {
  // Range-checked: a model file's preset is user input (a huge float is a named error).
  const JsonField f(j, "BC preset");
  BcPreset p;
  p.name = f.at("preset").asString();
  p.epochs = f.at("epochs").asInt(0, 1000000);
  p.batch = f.at("batch").asInt(1, 1 << 20);
  p.lr = f.at("lr").asDouble();
  p.hidden = f.at("hidden").asInt(1, 1 << 16);
  p.map_width = f.at("map_width").asInt(1, 1 << 16);
  p.max_trajectories = f.intOr("max_trajectories", 0, 0, 1 << 30);
  return p;
}

nlohmann::json metricMapConfigJson(const MetricMapConfig& c) {
  return {{"size", c.size},
          {"cell_m", c.cell_m},
          {"extent_cells", c.extent_cells},
          {"min_height", c.min_height},
          {"max_height", c.max_height},
          {"max_depth", c.max_depth},
          {"sample_size", {c.sample_width, c.sample_height}},
          {"camera_height", c.camera_height},
          {"hfov_deg", c.camera.hfov_deg}};
}

MetricMapConfig metricMapConfigFromJson(const nlohmann::json& j) {
  const JsonField f(j, "metric map config");
  MetricMapConfig c;
  c.size = f.at("size").asInt(1, 4096);
  c.cell_m = static_cast<float>(f.at("cell_m").asDouble());
  c.extent_cells = f.at("extent_cells").asInt(1, 1 << 16);
  c.min_height = static_cast<float>(f.at("min_height").asDouble());
  c.max_height = static_cast<float>(f.at("max_height").asDouble());
  c.max_depth = static_cast<float>(f.at("max_depth").asDouble());
  const JsonField s = f.at("sample_size");
  if (s.size() != 2) s.fail("is not [width, height]");
  c.sample_width = s.at(0).asInt(1, 4096);
  c.sample_height = s.at(1).asInt(1, 4096);
  c.camera_height = static_cast<float>(f.at("camera_height").asDouble());
  c.camera.hfov_deg = static_cast<float>(f.at("hfov_deg").asDouble());
  if (!(c.camera.hfov_deg > 0.0f && c.camera.hfov_deg < 180.0f)) f.at("hfov_deg").fail("is outside (0, 180)");
  return c;
}

std::vector<float> inflectionWeights(const std::vector<int>& actions, float coefficient) {
  std::vector<float> w(actions.size(), 1.0f);
  for (size_t t = 0; t < actions.size(); ++t)
    if (t == 0 || actions[t] != actions[t - 1]) w[t] = coefficient;
  return w;
}

agents::AgentInfo describeBcAgent(BcKind kind,
                                  std::function<std::shared_ptr<const agents::AgentModel>(const BcOptions&)> load,
                                  std::string default_model) {
  agents::AgentInfo info;
  info.name = bcKindName(kind);
  info.summary = kind == BcKind::Gru
                     ? "BC ResNet+GRU: frozen encoder features, previous action, 2-layer GRU (trained, no pose)"
                     : "BC ResNet+Metric Map: egocentric occupancy map from depth and ground-truth pose, MLP (uses pose)";
  info.uses_pose = kind == BcKind::MetricMap;
  info.sensors = {true, kind == BcKind::MetricMap};
  info.default_model = default_model;
  info.model_kind = bcKindName(kind);
  info.configure = [kind, load, default_model](agents::AgentOptions& o) {
    BcOptions b;
    b.kind = kind;
    b.model = o.getModelFile("model", default_model);
    b.torch_threads = static_cast<int>(o.getInt("torch_threads", 1));
    if (b.torch_threads < 1) fail("{}: option 'torch_threads' must be at least 1, got {}", o.source(), b.torch_threads);
    return agents::ModelLoader([load, b] { return load(b); });
  };
  return info;
}

}  // namespace navbench::bc
