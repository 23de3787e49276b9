#pragma once
// The catalogue of agents navbench can evaluate.
//
// A built-in agent (no heavy dependencies) is one file agents/<Name>Agent.cpp
// defining `AgentInfo describe<Name>Agent()`, listed in agents/CMakeLists.txt
// and in agents/BuiltinAgents.def. An agent with its own heavy dependencies
// (libtorch) lives in its own CMake targets under agents/<name>/ and adds its
// AgentInfo through the torch plugin's registration (PluginRegistry.h), so
// nothing below apps/ ever links it (README, "Adding a learned agent").
#include "agents/Agent.h"
#include "agents/AgentOptions.h"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace navbench::agents {

/// Loads an agent's model (weights, files); called at most once per run.
using ModelLoader = std::function<std::shared_ptr<const AgentModel>()>;

/// A model with no shared data: newAgent() calls `make`.
ModelLoader statelessModel(std::function<std::unique_ptr<Agent>()> make);

/// One registered agent: its name, a line of description, and how to read
/// its options and load its model.
struct AgentInfo {
  std::string name;     ///< what --agent takes, lower_snake
  std::string summary;  ///< one line for `navbench agents` style listings
  bool privileged = false;
  /// Reads and checks every option (cheap: loads nothing, throws
  /// navbench::Error on a bad value) and returns the model's loader.
  std::function<ModelLoader(AgentOptions& options)> configure;
  /// Sensors the agent reads (goal image included); unused ones are not rendered.
  Sensors sensors;
  /// Reads the true pose through EpisodeStart::pose (not privileged: the
  /// paper's metric-map baseline did); tables mark its rows with a dagger.
  bool uses_pose = false;
  /// A learned agent's shipped model (its manifest, models/<dir>/model.json;
  /// "" for agents without one), and the `kind` such a manifest declares:
  /// `reproduce --models DIR` hands DIR to every agent whose kind DIR's
  /// model.json declares, and DIR/<shipped dir name>/ to the others.
  std::string default_model, model_kind;
  /// Table 2's module columns of a run with these resolved options
  /// ("mpm", "waynet", "llw" to the labels the paper prints); empty: the
  /// agent has none ("-" in every column). The evaluator records them in the
  /// run's config.yaml (`table_columns`), so tables need no agent to read them.
  std::function<std::map<std::string, std::string>(const std::map<std::string, std::string>& options)>
      table_columns;
};

/// A chosen agent with validated, resolved options. Its model is loaded on
/// the first model() call and shared by every worker afterwards.
class AgentSpec {
 public:
  AgentSpec(AgentInfo info, const AgentOptions& resolved, ModelLoader loader);
  const std::string& name() const { return info_.name; }
  bool privileged() const { return info_.privileged; }
  bool usesPose() const { return info_.uses_pose; }
  const Sensors& sensors() const { return info_.sensors; }
  /// The options with every default filled in, as YAML (written to config.yaml).
  const std::string& optionsYaml() const { return options_yaml_; }
  /// Absolute paths of the model files the options name (hashed into provenance.json).
  const std::vector<std::string>& modelFiles() const { return model_files_; }
  /// Table 2's module columns of these options (AgentInfo::table_columns; empty: none).
  const std::map<std::string, std::string>& tableColumns() const { return table_columns_; }
  /// The shared model, loaded once (thread-safe). Throws what the loader
  /// throws (navbench::Error naming a bad file).
  std::shared_ptr<const AgentModel> model() const;

 private:
  struct Loaded;
  AgentInfo info_;
  std::string options_yaml_;
  std::vector<std::string> model_files_;
  std::map<std::string, std::string> table_columns_;
  std::shared_ptr<Loaded> loaded_;  // shared by copies of this spec
};

class AgentRegistry {
 public:
  /// The registry of every built-in agent (agents/BuiltinAgents.def).
  static const AgentRegistry& builtin();

  /// Adds an agent; throws navbench::Error when the name is taken or empty.
  void add(AgentInfo info);
  /// Adds a family of agents named `prefix` + anything (Python agents,
  /// "py:module:Class"): `make` builds the AgentInfo of a full name, or
  /// throws navbench::Error naming what is wrong with it. `pattern` shows
  /// the form in the unknown-agent error.
  void addFamily(std::string prefix, std::string pattern, std::function<AgentInfo(const std::string& name)> make);
  /// The same for names ending in `suffix` (wrappers: "<agent>+sling").
  void addSuffixFamily(std::string suffix, std::string pattern,
                       std::function<AgentInfo(const std::string& name)> make);
  /// Names in registration order (families' members are not listed).
  std::vector<std::string> names() const;
  /// Null when unknown. A family member's info is made on first use and
  /// kept (thread-safe); a malformed member name throws.
  const AgentInfo* find(const std::string& name) const;

  /// Resolves `name` with options `yaml` (a YAML mapping, "" = none) from
  /// `source`; relative model files resolve against `base_dir`. Throws
  /// navbench::Error for an unknown agent (listing the known names), a bad
  /// option value or an unknown option key (naming source and key). Loads
  /// no model.
  AgentSpec resolve(const std::string& name, const std::string& yaml = "", const std::string& source = "<defaults>",
                    const std::string& base_dir = "") const;
  /// As resolve(), options read from the YAML file `path` (empty = none),
  /// model files relative to the file's directory. The file holds a mapping
  /// of options, optionally nested under the key `agent_options` (so a run's
  /// config.yaml can be fed back). Throws navbench::Error naming the file for
  /// a missing or malformed file.
  AgentSpec resolveFile(const std::string& name, const std::string& path) const;

 private:
  struct Family {
    std::string prefix, suffix, pattern;
    std::function<AgentInfo(const std::string&)> make;
  };
  std::vector<AgentInfo> agents_;
  std::vector<Family> families_;
  struct Members;  // family members made so far (stable addresses, a mutex)
  std::shared_ptr<Members> members_;
};

}  // namespace navbench::agents
