#pragma once
// Python agents: the agent family "py:<module>:<Class>" of the catalogue,
// run through libnavbench_python_agents.so (apps/PythonEntry.h), loaded
// from the navbench executable's directory on first use.
#include "agents/AgentRegistry.h"

#include <string>

namespace navbench::app {

/// The AgentInfo of `name` = "py:<module>:<Class>" (module dotted, both
/// Python identifiers): every agent option becomes a keyword argument of
/// the class. The module is imported here, to read the class's declared
/// `sensors` and `uses_pose` (AgentInfo::sensors, AgentInfo::uses_pose).
/// Throws navbench::Error for a malformed name, a module or class that does
/// not import, or a bad declaration.
agents::AgentInfo pythonAgentInfo(const std::string& name);

}  // namespace navbench::app
