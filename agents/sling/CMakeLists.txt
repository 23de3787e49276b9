# navbench_sling: SLING's last mile (torch-free): the goal camera's pose from
# keypoint matches, depth and PnP, and the wrapper that drives there around
# any registered agent ("<agent>+sling").
add_library(navbench_sling
  GoalPose.cpp
  LastMile.cpp
)
target_link_libraries(navbench_sling
  PUBLIC navbench_agents navbench_feudalnav ${OpenCV_LIBS}
  PRIVATE navbench_warnings)
