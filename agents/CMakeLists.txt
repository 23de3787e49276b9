# navbench_agents: the Agent interface, its registry and the baselines. Agents
# see sim observation types only: never the Simulator, never episodes.
# Every agents/<Name>Agent.cpp is picked up, so adding an agent needs no edit
# here: one new file plus one line in BuiltinAgents.def.
file(GLOB navbench_agent_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Agent.cpp)
add_library(navbench_agents
  AgentOptions.cpp
  AgentRegistry.cpp
  ${navbench_agent_sources}
)
target_link_libraries(navbench_agents
  PUBLIC navbench_sim yaml-cpp fmt::fmt
  PRIVATE navbench_warnings)
