#pragma once
// An agent's options, read from a YAML mapping. Each agent asks for its keys
// with their defaults; what it asks for is recorded so the resolved options
// (defaults filled in) can be written back into a run directory, and so keys
// nobody asked for are reported as errors instead of silently ignored.
// (yaml-cpp stays inside AgentOptions.cpp.)
#include <cstdint>
#include <memory>
#include <set>
#include <map>
#include <string>
#include <vector>

namespace navbench::agents {

class AgentOptions {
 public:
  /// `yaml` holds a YAML mapping, or is empty / "~" / "null" for no options;
  /// `source` names where it came from (a file path or "<defaults>") for
  /// error messages; relative file options resolve against `base_dir` (the
  /// directory of the config file; "" = the working directory). Throws
  /// navbench::Error naming the source when `yaml` is not valid YAML or not
  /// a mapping.
  explicit AgentOptions(const std::string& yaml = "", std::string source = "<defaults>", std::string base_dir = "");
  ~AgentOptions();
  AgentOptions(AgentOptions&&) noexcept;
  AgentOptions& operator=(AgentOptions&&) noexcept;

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
  /// A model file (weights, manifest): the path as given, resolved against
  /// the config file's directory when relative, made absolute. The file must
  /// exist; it is listed in modelFiles() (its hash goes into provenance.json).
  /// Throws navbench::Error naming the source, key and path otherwise.
  std::string getModelFile(const std::string& key, const std::string& fallback);

  /// Every given option, for agents that take arbitrary ones (Python agents'
  /// keyword arguments): the given mapping as YAML text ("" when none), each
  /// key counted as asked for and resolved as given.
  std::string takeAll();
  /// Throws navbench::Error naming the source, every key that was given but
  /// never asked for, and the keys `agent` knows.
  void requireAllUsed(const std::string& agent) const;

  /// The options as resolved (every key asked for, with its effective
  /// value), as a YAML mapping in block style.
  std::string resolvedYaml() const;
  /// The same, each value as its text (scalars as written, others as
  /// one-line YAML), by key.
  std::map<std::string, std::string> resolvedValues() const;
  /// Absolute paths of every file read through getModelFile().
  const std::vector<std::string>& modelFiles() const { return model_files_; }
  const std::string& source() const { return source_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string source_;
  std::string base_dir_;
  std::set<std::string> asked_;
  std::vector<std::string> model_files_;
};

}  // namespace navbench::agents
