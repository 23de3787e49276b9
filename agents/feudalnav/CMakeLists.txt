# FeudalNav, in four targets:
#  - navbench_feudalnav: its torch-free runtime (the goal check on perception/'s
#    keypoint matches, the high-level manager's clusters and model interfaces,
#    the model directories' manifests);
#  - navbench_feudalnav_maps (maps.cmake): the landmark Isomap, the memory
#    proxy map and the lower tiers' configuration and inputs;
#  - navbench_feudalnav_tiers (tiers.cmake, torch): the networks and the agent's
#    model, as the torch plugin loads it;
#  - navbench_feudalnav_train (train/, torch): everything `train feudalnav`,
#    `train hlm` and `train clicknet` do; the only FeudalNav code that reads
#    demonstrations.
add_library(navbench_feudalnav
  KeypointClusters.cpp
  HlmModel.cpp
  GoalMatch.cpp
  GoalThresholds.cpp
  FeudalNavAgentInfo.cpp
  FeudalNavManifest.cpp
  HlmManifest.cpp
  WayNetManifest.cpp
)
target_link_libraries(navbench_feudalnav
  PUBLIC navbench_agents navbench_sim navbench_perception navbench_feudalnav_maps navbench_learn_headers
    ${OpenCV_LIBS} Eigen3::Eigen
  PRIVATE navbench_warnings)
include(maps.cmake)
include(tiers.cmake)
add_subdirectory(train)
