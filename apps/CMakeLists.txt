# The navbench CLI: one cmd_*.cpp per subcommand.
add_executable(navbench
  main.cpp
  AgentCatalog.cpp
  cmd_render.cpp
  cmd_bench_sim.cpp
  cmd_table.cpp
  cmd_report.cpp
  cmd_eval.cpp
  cmd_reproduce.cpp
  cmd_bench_eval.cpp
  cmd_episodes.cpp
  cmd_scenes.cpp
  cmd_geodesic.cpp
  cmd_demos.cpp
  cmd_hlm.cpp
  TrainHomes.cpp
  DemoSheet.cpp
  Plugin.cpp
  PythonPlugin.cpp
  Mpi.cpp
)
navbench_include_root(navbench apps)
target_link_libraries(navbench PRIVATE navbench_warnings navbench_eval navbench_demos navbench_feudalnav navbench_feudalnav_maps navbench_sling navbench_bc CLI11::CLI11
  nlohmann_json::nlohmann_json yaml-cpp)

# Commands that need libtorch call it through a plugin loaded on demand
# (TorchPlugin.h): the executable itself never links torch.
target_sources(navbench PRIVATE cmd_train.cpp cmd_train_hlm.cpp cmd_train_feudalnav.cpp cmd_train_bc.cpp GoalCalibration.cpp cmd_viz_hlm.cpp TorchPlugin.cpp)
# The shipped weights (models/<agent>-cpu) are the default models of the learned agents.
target_compile_definitions(navbench PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(navbench PRIVATE navbench_learn_headers ${CMAKE_DL_LIBS})
if(NAVBENCH_PY)
  add_dependencies(navbench navbench_python_agents)  # python/CMakeLists.txt
endif()
# `eval --mpi`, `reproduce --mpi`: MPI when found (Debian's libopenmpi-dev).
if(MPI_CXX_FOUND)
  target_link_libraries(navbench PRIVATE MPI::MPI_CXX)
  target_compile_definitions(navbench PRIVATE NAVBENCH_HAVE_MPI=1)
endif()
if(NAVBENCH_TORCH)
  add_dependencies(navbench navbench_torch)
  # The plugin (TorchEntry.h), next to the navbench executable. Only its
  # entry point is exported.
  add_library(navbench_torch MODULE TorchEntryPoints.cpp)
  navbench_include_root(navbench_torch apps)
  target_link_libraries(navbench_torch PRIVATE navbench_learn navbench_feudalnav_hlm navbench_feudalnav_tiers navbench_bc_torch navbench_warnings)
  set_target_properties(navbench_torch PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps
    CXX_VISIBILITY_PRESET hidden)
  target_link_options(navbench_torch PRIVATE -Wl,--exclude-libs,ALL)
endif()
