#pragma once
// The catalogue of agents navbench can evaluate. Adding an agent is one new
// file agents/<Name>Agent.cpp defining `AgentInfo describe<Name>Agent()` plus
// one line NAVBENCH_AGENT(<Name>Agent) in agents/BuiltinAgents.def (see the
// README, "How to add an agent").
#include "agents/Agent.h"
#include "agents/AgentOptions.h"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace navbench::agents {

/// One registered agent: its name, a line of description, and a factory that
/// reads its options (throwing navbench::Error on bad values).
struct AgentInfo {
  std::string name;     ///< what --agent takes, lower_snake
  std::string summary;  ///< one line for `navbench agents` style listings
  bool privileged = false;
  /// Builds an agent, reading its options from `options`.
  std::function<std::unique_ptr<Agent>(AgentOptions& options)> create;
  /// Sensors the agent reads (goal image included); unused ones are not rendered.
  Sensors sensors;
};

/// A chosen agent with validated, resolved options: builds as many identical
/// instances as the evaluator has threads.
class AgentSpec {
 public:
  AgentSpec(AgentInfo info, YAML::Node resolved);
  const std::string& name() const { return info_.name; }
  bool privileged() const { return info_.privileged; }
  const Sensors& sensors() const { return info_.sensors; }
  /// The options with every default filled in (written to config.yaml).
  const YAML::Node& options() const { return resolved_; }
  /// A fresh agent instance configured with options().
  std::unique_ptr<Agent> create() const;

 private:
  AgentInfo info_;
  YAML::Node resolved_;
};

class AgentRegistry {
 public:
  /// The registry of every built-in agent (agents/BuiltinAgents.def).
  static const AgentRegistry& builtin();

  /// Adds an agent; throws navbench::Error when the name is taken or empty.
  void add(AgentInfo info);
  /// Names in registration order.
  std::vector<std::string> names() const;
  /// Null when unknown.
  const AgentInfo* find(const std::string& name) const;

  /// Resolves `name` with options `config` (a YAML mapping or null) from
  /// `source`. Throws navbench::Error for an unknown agent (listing the known
  /// names), a bad option value or an unknown option key (naming source+key).
  AgentSpec resolve(const std::string& name, const YAML::Node& config = YAML::Node(),
                    const std::string& source = "<defaults>") const;
  /// As resolve(), options read from the YAML file `path` (empty = none).
  /// The file holds a mapping of options, optionally nested under the key
  /// `agent_options` (so a run's config.yaml can be fed back). Throws
  /// navbench::Error naming the file for a missing or malformed file.
  AgentSpec resolveFile(const std::string& name, const std::string& path) const;

 private:
  std::vector<AgentInfo> agents_;
};

}  // namespace navbench::agents
