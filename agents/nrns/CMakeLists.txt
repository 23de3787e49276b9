# navbench_nrns: the NRNS baseline's torch-free parts (ghost nodes from the
# agent's own depth; the planner is agents/GridDistance.h).
add_library(navbench_nrns
  Ghosts.cpp
  LocalNav.cpp
  TopoGraph.cpp
  NrnsPolicy.cpp
  GraphTensors.cpp
)
target_link_libraries(navbench_nrns
  PUBLIC navbench_agents ${OpenCV_LIBS}
  PRIVATE navbench_warnings)
# Training's torch-free parts: the labels, the distance network's samples and
# the data read from a demonstration set.
add_library(navbench_nrns_labels train/NrnsLabels.cpp train/NrnsSamples.cpp train/NrnsData.cpp)
target_link_libraries(navbench_nrns_labels PUBLIC navbench_nrns navbench_demos navbench_nav PRIVATE navbench_warnings)
if(NAVBENCH_TORCH)
  # The networks (torch): linked into the torch plugin and its tests only.
  add_library(navbench_nrns_torch DistanceGcn.cpp TargetHeads.cpp)
  target_link_libraries(navbench_nrns_torch
    PUBLIC navbench_nrns navbench_learn
    PRIVATE navbench_warnings)
  # Training's torch parts: batches and losses.
  add_library(navbench_nrns_train train/NrnsFit.cpp)
  target_link_libraries(navbench_nrns_train
    PUBLIC navbench_nrns_torch navbench_nrns_labels
    PRIVATE navbench_warnings)
endif()
