#include "agents/AgentOptions.h"

#include "core/Error.h"

#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <vector>

namespace navbench::agents {

struct AgentOptions::Impl {
  YAML::Node given;
  YAML::Node resolved{YAML::NodeType::Map};

  YAML::Node lookup(const std::string& key) const {
    if (!given || !given.IsMap()) return YAML::Node();
    // operator[] on a const node does not insert the key.
    const YAML::Node& constGiven = given;
    return constGiven[key];
  }
};

AgentOptions::AgentOptions(const std::string& yaml, std::string source, std::string base_dir)
    : impl_(std::make_unique<Impl>()), source_(std::move(source)), base_dir_(std::move(base_dir)) {
  try {
    impl_->given = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    fail("{}: agent options are not valid YAML: {}", source_, e.what());
  }
  if (impl_->given && !impl_->given.IsNull() && !impl_->given.IsMap()) {
    fail("{}: agent options must be a YAML mapping of key: value", source_);
  }
  if (impl_->given.IsMap())
    for (const auto& kv : impl_->given)
      if (!kv.first.IsScalar()) fail("{}: an option's name must be a plain word, got a {}", source_,
                                     kv.first.IsMap() ? "mapping" : kv.first.IsSequence() ? "sequence" : "null");
}

AgentOptions::~AgentOptions() = default;
AgentOptions::AgentOptions(AgentOptions&&) noexcept = default;
AgentOptions& AgentOptions::operator=(AgentOptions&&) noexcept = default;

double AgentOptions::getDouble(const std::string& key, double fallback) {
  asked_.insert(key);
  double value = fallback;
  if (YAML::Node n = impl_->lookup(key); n && !n.IsNull()) {
    if (!n.IsScalar()) fail("{}: option '{}' must be a number", source_, key);
    try {
      value = n.as<double>();
    } catch (const YAML::Exception&) {
      fail("{}: option '{}' must be a number, got '{}'", source_, key, n.Scalar());
    }
    if (!std::isfinite(value)) fail("{}: option '{}' must be finite, got '{}'", source_, key, n.Scalar());
  }
  // Shortest round-trip text: 0.1 stays "0.1" in config.yaml (yaml-cpp would
  // write 17 digits).
  impl_->resolved[key] = fmt::format("{}", value);
  return value;
}

int64_t AgentOptions::getInt(const std::string& key, int64_t fallback) {
  asked_.insert(key);
  int64_t value = fallback;
  if (YAML::Node n = impl_->lookup(key); n && !n.IsNull()) {
    if (!n.IsScalar()) fail("{}: option '{}' must be an integer", source_, key);
    try {
      value = n.as<int64_t>();
    } catch (const YAML::Exception&) {
      fail("{}: option '{}' must be an integer, got '{}'", source_, key, n.Scalar());
    }
  }
  impl_->resolved[key] = value;
  return value;
}

bool AgentOptions::getBool(const std::string& key, bool fallback) {
  asked_.insert(key);
  bool value = fallback;
  if (YAML::Node n = impl_->lookup(key); n && !n.IsNull()) {
    if (!n.IsScalar()) fail("{}: option '{}' must be true or false", source_, key);
    try {
      value = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail("{}: option '{}' must be true or false, got '{}'", source_, key, n.Scalar());
    }
  }
  impl_->resolved[key] = value;
  return value;
}

std::string AgentOptions::getString(const std::string& key, const std::string& fallback) {
  asked_.insert(key);
  std::string value = fallback;
  if (YAML::Node n = impl_->lookup(key); n && !n.IsNull()) {
    if (!n.IsScalar()) fail("{}: option '{}' must be a string", source_, key);
    value = n.Scalar();
  }
  impl_->resolved[key] = value;
  return value;
}

std::string AgentOptions::getChoice(const std::string& key, const std::string& fallback,
                                    const std::set<std::string>& allowed) {
  const std::string value = getString(key, fallback);
  if (!allowed.count(value)) {
    fail("{}: option '{}' is '{}', expected one of {}", source_, key, value,
         fmt::join(allowed, ", "));
  }
  return value;
}

std::string AgentOptions::getModelFile(const std::string& key, const std::string& fallback) {
  namespace fs = std::filesystem;
  const std::string given = getString(key, fallback);
  if (given.empty()) fail("{}: option '{}' must name a model file", source_, key);
  fs::path p(given);
  if (p.is_relative() && !base_dir_.empty()) p = fs::path(base_dir_) / p;
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(fs::absolute(p), ec);
  const std::string path = ec ? fs::absolute(p).string() : abs.string();
  // The non-throwing form: a name too long for the file system is a missing file, not a crash.
  std::error_code missing;
  if (!fs::is_regular_file(path, missing)) fail("{}: option '{}': model file '{}' does not exist", source_, key, path);
  impl_->resolved[key] = path;
  model_files_.push_back(path);
  return path;
}

std::string AgentOptions::takeAll() {
  const YAML::Node& given = impl_->given;
  if (!given || !given.IsMap() || given.size() == 0) return "";
  for (const auto& kv : given) {
    const std::string key = kv.first.as<std::string>();
    asked_.insert(key);
    impl_->resolved[key] = YAML::Clone(kv.second);
  }
  YAML::Emitter out;
  out << given;
  return out.c_str();
}

std::string AgentOptions::resolvedYaml() const {
  YAML::Emitter out;
  out << impl_->resolved;
  return out.c_str();
}

std::map<std::string, std::string> AgentOptions::resolvedValues() const {
  std::map<std::string, std::string> out;
  for (const auto& kv : impl_->resolved) {
    YAML::Emitter text;
    text << YAML::Flow << kv.second;
    out[kv.first.as<std::string>()] = kv.second.IsScalar() ? kv.second.Scalar() : std::string(text.c_str());
  }
  return out;
}

void AgentOptions::requireAllUsed(const std::string& agent) const {
  const YAML::Node& given = impl_->given;
  if (!given || !given.IsMap()) return;
  std::vector<std::string> unknown;
  for (const auto& kv : given) {
    const std::string key = kv.first.as<std::string>();
    if (!asked_.count(key)) unknown.push_back(key);
  }
  if (unknown.empty()) return;
  if (asked_.empty()) {
    fail("{}: unknown option(s) {} for agent '{}' (it takes no options)", source_,
         fmt::join(unknown, ", "), agent);
  }
  fail("{}: unknown option(s) {} for agent '{}' (known: {})", source_, fmt::join(unknown, ", "),
       agent, fmt::join(asked_, ", "));
}

}  // namespace navbench::agents
