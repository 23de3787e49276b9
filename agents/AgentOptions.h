#pragma once
// An agent's options, read from a YAML mapping. Each agent asks for its keys
// with their defaults; what it asks for is recorded so the resolved options
// (defaults filled in) can be written back into a run directory, and so keys
// nobody asked for are reported as errors instead of silently ignored.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <string>

namespace navbench::agents {

class AgentOptions {
 public:
  /// `node` is a YAML mapping or null (no options); `source` names where it
  /// came from (a file path or "<defaults>") for error messages. Throws
  /// navbench::Error when `node` is neither null nor a mapping.
  explicit AgentOptions(YAML::Node node = YAML::Node(), std::string source = "<defaults>");

  /// Reads `key` or returns `fallback` when absent. Throws navbench::Error
  /// naming the source and the key when the value has the wrong type (or is
  /// not finite, for numbers).
  double getDouble(const std::string& key, double fallback);
  int64_t getInt(const std::string& key, int64_t fallback);
  bool getBool(const std::string& key, bool fallback);
  std::string getString(const std::string& key, const std::string& fallback);
  /// As getString, but the value must be one of `allowed`.
  std::string getChoice(const std::string& key, const std::string& fallback,
                        const std::set<std::string>& allowed);

  /// Throws navbench::Error naming the source, every key that was given but
  /// never asked for, and the keys `agent` knows.
  void requireAllUsed(const std::string& agent) const;

  /// The options as resolved: every key asked for, with its effective value.
  const YAML::Node& resolved() const { return resolved_; }
  const std::string& source() const { return source_; }

 private:
  YAML::Node lookup(const std::string& key);

  YAML::Node given_;
  YAML::Node resolved_;
  std::string source_;
  std::set<std::string> asked_;
};

}  // namespace navbench::agents
