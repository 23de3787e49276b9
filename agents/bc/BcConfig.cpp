#include "agents/bc/BcConfig.h"

#include "core/Error.h"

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
  BcPreset p;
  try {
    p.name = j.at("preset").get<std::string>();
    p.epochs = j.at("epochs").get<int>();
    p.batch = j.at("batch").get<int>();
    p.lr = j.at("lr").get<double>();
    p.hidden = j.at("hidden").get<int>();
    p.map_width = j.at("map_width").get<int>();
    p.max_trajectories = j.value("max_trajectories", 0);
  } catch (const nlohmann::json::exception& e) {
    fail("BC preset: {}", e.what());
  }
  if (p.hidden < 1 || p.map_width < 1) fail("BC preset: hidden {} and map_width {} must be >= 1", p.hidden, p.map_width);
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
  MetricMapConfig c;
  try {
    c.size = j.at("size").get<int>();
    c.cell_m = j.at("cell_m").get<float>();
    c.extent_cells = j.at("extent_cells").get<int>();
    c.min_height = j.at("min_height").get<float>();
    c.max_height = j.at("max_height").get<float>();
    c.max_depth = j.at("max_depth").get<float>();
    const auto s = j.at("sample_size").get<std::array<int, 2>>();
    c.sample_width = s[0];
    c.sample_height = s[1];
    c.camera_height = j.at("camera_height").get<float>();
    c.camera.hfov_deg = j.at("hfov_deg").get<float>();
  } catch (const nlohmann::json::exception& e) {
    fail("metric map config: {}", e.what());
  }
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
