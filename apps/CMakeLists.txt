# The navbench CLI: one cmd_*.cpp per subcommand.
add_executable(navbench
  main.cpp
  AgentCatalog.cpp
  cmd_render.cpp
  cmd_bench_sim.cpp
  cmd_table.cpp
  cmd_eval.cpp
  cmd_reproduce.cpp
  cmd_episodes.cpp
  cmd_scenes.cpp
  cmd_geodesic.cpp
  cmd_demos.cpp
  cmd_hlm.cpp
  TrainHomes.cpp
  DemoSheet.cpp
)
navbench_include_root(navbench apps)
target_link_libraries(navbench PRIVATE navbench_warnings navbench_eval navbench_demos navbench_feudalnav CLI11::CLI11
  nlohmann_json::nlohmann_json yaml-cpp)

# Commands that need libtorch call it through a plugin loaded on demand
# (TorchPlugin.h): the executable itself never links torch.
target_sources(navbench PRIVATE cmd_train.cpp TorchPlugin.cpp)
target_link_libraries(navbench PRIVATE navbench_learn_headers ${CMAKE_DL_LIBS})
if(NAVBENCH_TORCH)
  add_dependencies(navbench navbench_torch)
endif()
