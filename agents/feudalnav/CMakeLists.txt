# navbench_feudalnav: FeudalNav's torch-free parts (keypoint matching and the
# high-level manager's clusters). Torch-based tiers go in a target of their own.
add_library(navbench_feudalnav
  DescriptorDistance.cpp
  KeypointMatcher.cpp
  KeypointClusters.cpp
  HlmModel.cpp
  GoalMatch.cpp
  GoalThresholds.cpp
  FeudalNavAgentInfo.cpp
)
target_link_libraries(navbench_feudalnav
  PUBLIC navbench_agents navbench_sim navbench_demos navbench_feudalnav_maps ${OpenCV_LIBS} Eigen3::Eigen
  PRIVATE navbench_warnings)
include(maps.cmake)
include(hlm.cmake)
include(tiers.cmake)
