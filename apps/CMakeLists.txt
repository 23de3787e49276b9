# The navbench CLI: one cmd_*.cpp per subcommand.
add_executable(navbench
  main.cpp
)
target_link_libraries(navbench PRIVATE navbench_warnings navbench_sim navbench_scenes
  CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
