#include "eval/SimSettings.h"

#include "core/Error.h"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace navbench::eval {

namespace {

std::string flow(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

bool readBool(const YAML::Node& n, const std::string& where, const std::string& field) {
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail("{}: '{}' must be true or false, got {}", where, field, flow(n));
  }
}

float readNumber(const YAML::Node& n, const std::string& where, const std::string& field) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail("{}: '{}' must be a number, got {}", where, field, flow(n));
  }
  if (!std::isfinite(v)) fail("{}: '{}' must be finite, got {}", where, field, flow(n));
  return static_cast<float>(v);
}

/// A block's fields by name; any other key is an error naming it.
void readBlock(const YAML::Node& block, const std::string& where, const std::string& name,
               const std::map<std::string, float*>& numbers, const std::map<std::string, bool*>& flags = {}) {
  if (!block.IsMap()) fail("{}: '{}' must be a mapping, got {}", where, name, flow(block));
  for (const auto& kv : block) {
    const std::string key = kv.first.as<std::string>();
    const std::string field = name + "." + key;
    if (const auto n = numbers.find(key); n != numbers.end()) {
      *n->second = readNumber(kv.second, where, field);
    } else if (const auto f = flags.find(key); f != flags.end()) {
      *f->second = readBool(kv.second, where, field);
    } else {
      std::string known;
      for (const auto& [k, v] : numbers) known += (known.empty() ? "" : ", ") + k;
      for (const auto& [k, v] : flags) known += ", " + k;
      fail("{}: unknown field '{}' (known: {})", where, field, known);
    }
  }
}

/// A model's float fields by name, pointing into `model`.
template <typename Model>
std::map<std::string, float*> fieldPointers(Model& model, const std::vector<sim::NoiseField<Model>>& fields) {
  std::map<std::string, float*> out;
  for (const auto& f : fields) out[f.name] = &(model.*f.member);
  return out;
}

/// Shortest round-trip decimals (0.0775f as 0.0775, not 0.07750000357).
std::string shortest(float v) { return fmt::format("{}", v); }

}  // namespace

bool SimSettings::isDefault() const { return sliding && !actuation.active() && !pose.active(); }

SimSettings parseSimSettings(const std::string& yaml_text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail("{} is not valid YAML: {}", where, e.what());
  }
  SimSettings s;
  if (!root || root.IsNull()) return s;
  if (!root.IsMap()) fail("{}: expected a mapping at the top level, got {}", where, flow(root));
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "sliding") {
      s.sliding = readBool(kv.second, where, key);
    } else if (key == "actuation_noise") {
      readBlock(kv.second, where, key, fieldPointers(s.actuation, sim::actuationFields()));
    } else if (key == "pose_noise") {
      readBlock(kv.second, where, key, fieldPointers(s.pose, sim::poseFields()), {{"accumulate", &s.pose.accumulate}});
    } else {
      fail("{}: unknown field '{}' (known: sliding, actuation_noise, pose_noise)", where, key);
    }
  }
  const std::string actuation = where + ": actuation_noise";
  const std::string pose = where + ": pose_noise";
  sim::validate(s.actuation, actuation.c_str());
  sim::validate(s.pose, pose.c_str());
  return s;
}

SimSettings readSimSettings(const std::string& file) {
  std::ifstream in(file);
  if (!in) fail("sim config '{}' cannot be read", file);
  std::stringstream text;
  text << in.rdbuf();
  return parseSimSettings(text.str(), "sim config '" + file + "'");
}

YAML::Node simSettingsNode(const SimSettings& s) {
  YAML::Node n(YAML::NodeType::Map);
  n["sliding"] = s.sliding;
  YAML::Node a(YAML::NodeType::Map);
  for (const auto& f : sim::actuationFields()) a[f.name] = shortest(s.actuation.*f.member);
  n["actuation_noise"] = a;
  YAML::Node p(YAML::NodeType::Map);
  for (const auto& f : sim::poseFields()) p[f.name] = shortest(s.pose.*f.member);
  p["accumulate"] = s.pose.accumulate;
  n["pose_noise"] = p;
  return n;
}

std::string simSettingsJson(const SimSettings& s) {
  nlohmann::json j;
  j["sliding"] = s.sliding;
  for (const auto& f : sim::actuationFields()) j["actuation_noise"][f.name] = std::stod(shortest(s.actuation.*f.member));
  for (const auto& f : sim::poseFields()) j["pose_noise"][f.name] = std::stod(shortest(s.pose.*f.member));
  j["pose_noise"]["accumulate"] = s.pose.accumulate;
  return j.dump();
}

std::string simSettingsLabel(const SimSettings& s) {
  std::string label;
  const auto add = [&](const char* part) { label += (label.empty() ? "" : ", ") + std::string(part); };
  if (s.actuation.active()) add("actuation noise");
  if (s.pose.active()) add("pose noise");
  if (!s.sliding) add("no sliding");
  return label;
}

}  // namespace navbench::eval
