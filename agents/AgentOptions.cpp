#include "agents/AgentOptions.h"

#include "core/Error.h"

#include <fmt/ranges.h>

#include <cmath>
#include <vector>

namespace navbench::agents {

AgentOptions::AgentOptions(YAML::Node node, std::string source)
    : given_(node), resolved_(YAML::NodeType::Map), source_(std::move(source)) {
  if (given_ && !given_.IsNull() && !given_.IsMap()) {
    fail("{}: agent options must be a YAML mapping of key: value", source_);
  }
}

YAML::Node AgentOptions::lookup(const std::string& key) {
  asked_.insert(key);
  if (!given_ || !given_.IsMap()) return YAML::Node();
  // operator[] on a const node does not insert the key.
  const YAML::Node& constGiven = given_;
  return constGiven[key];
}

double AgentOptions::getDouble(const std::string& key, double fallback) {
  double value = fallback;
  if (YAML::Node n = lookup(key); n && !n.IsNull()) {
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
  resolved_[key] = fmt::format("{}", value);
  return value;
}

int64_t AgentOptions::getInt(const std::string& key, int64_t fallback) {
  int64_t value = fallback;
  if (YAML::Node n = lookup(key); n && !n.IsNull()) {
    if (!n.IsScalar()) fail("{}: option '{}' must be an integer", source_, key);
    try {
      value = n.as<int64_t>();
    } catch (const YAML::Exception&) {
      fail("{}: option '{}' must be an integer, got '{}'", source_, key, n.Scalar());
    }
  }
  resolved_[key] = value;
  return value;
}

bool AgentOptions::getBool(const std::string& key, bool fallback) {
  bool value = fallback;
  if (YAML::Node n = lookup(key); n && !n.IsNull()) {
    if (!n.IsScalar()) fail("{}: option '{}' must be true or false", source_, key);
    try {
      value = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail("{}: option '{}' must be true or false, got '{}'", source_, key, n.Scalar());
    }
  }
  resolved_[key] = value;
  return value;
}

std::string AgentOptions::getString(const std::string& key, const std::string& fallback) {
  std::string value = fallback;
  if (YAML::Node n = lookup(key); n && !n.IsNull()) {
    if (!n.IsScalar()) fail("{}: option '{}' must be a string", source_, key);
    value = n.Scalar();
  }
  resolved_[key] = value;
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

void AgentOptions::requireAllUsed(const std::string& agent) const {
  if (!given_ || !given_.IsMap()) return;
  std::vector<std::string> unknown;
  for (const auto& kv : given_) {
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
