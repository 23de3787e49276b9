# navbench_nrns: the NRNS baseline's torch-free parts (ghost nodes from the
# agent's own depth, the graph, the local planner on agents/GridDistance.h,
# the decision loop, presets and registry entries).
add_library(navbench_nrns
  Ghosts.cpp
  LocalNav.cpp
  TopoGraph.cpp
  NrnsPolicy.cpp
  GraphTensors.cpp
  NrnsConfig.cpp
)
target_link_libraries(navbench_nrns
  PUBLIC navbench_agents ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE navbench_warnings)
# Training's torch-free parts: the labels, the distance network's samples and
# the data read from a demonstration set.
add_library(navbench_nrns_labels train/NrnsLabels.cpp train/NrnsSamples.cpp train/NrnsData.cpp)
target_link_libraries(navbench_nrns_labels PUBLIC navbench_nrns navbench_demos navbench_nav PRIVATE navbench_warnings)
if(NAVBENCH_TORCH)
  # The networks and the agent (torch): linked into the torch plugin and its tests only.
  add_library(navbench_nrns_torch DistanceGcn.cpp TargetHeads.cpp NrnsNetworks.cpp NrnsAgent.cpp)
  target_link_libraries(navbench_nrns_torch
    PUBLIC navbench_nrns navbench_learn
    PRIVATE navbench_warnings)
  # Training's torch parts (batches, losses, the trainer) and the plugin's entry.
  add_library(navbench_nrns_train train/NrnsFit.cpp train/NrnsTraining.cpp train/NrnsPlugin.cpp)
  target_link_libraries(navbench_nrns_train
    PUBLIC navbench_nrns_torch navbench_nrns_labels CLI11::CLI11
    PRIVATE navbench_warnings)
  target_compile_definitions(navbench_nrns_train PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  navbench_torch_plugin_part(TARGET navbench_nrns_train REGISTER navbench::nrns::registerNrnsPlugin
    HEADER agents/nrns/train/NrnsPlugin.h)
endif()
