# navbench_agents: the Agent interface, its registry and the non-learned
# baselines. Agents see sim observation types only: never the Simulator,
# never episodes. A built-in agent is one <Name>Agent.cpp listed here plus one
# line in BuiltinAgents.def; an agent with heavy dependencies (libtorch) lives
# in its own target under agents/<name>/ and registers itself explicitly
# (see agents/AgentRegistry.h).
add_library(navbench_agents
  AgentOptions.cpp
  AgentRegistry.cpp
  DetWorker.cpp
  ClickRule.cpp
  GridDistance.cpp
  RandomAgent.cpp
  OracleAgent.cpp
)
navbench_include_root(navbench_agents agents)
target_link_libraries(navbench_agents
  PUBLIC navbench_sim
  PRIVATE navbench_warnings yaml-cpp)

# Learned agents, one directory each.
add_subdirectory(feudalnav)
add_subdirectory(sling)
add_subdirectory(bc)
add_subdirectory(nrns)
add_subdirectory(ddppo)
