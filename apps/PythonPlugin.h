#pragma once
// Python agents: the agent family "py:<module>:<Class>" of the catalogue,
// run through libnavbench_python_agents.so (apps/PythonEntry.h), loaded
// from the navbench executable's directory on first use.
#include "agents/AgentRegistry.h"

#include <string>

namespace navbench::app {

/// The AgentInfo of `name` = "py:<module>:<Class>" (module dotted, both
/// Python identifiers): every agent option becomes a keyword argument of
/// the class. Throws navbench::Error for a malformed name; the module is
/// imported only when the model loads.
agents::AgentInfo pythonAgentInfo(const std::string& name);

}  // namespace navbench::app
