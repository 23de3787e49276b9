# navbench_sling: SLING's last mile (torch-free): the goal camera's pose from
# keypoint matches, depth and PnP.
add_library(navbench_sling
  GoalPose.cpp
)
target_link_libraries(navbench_sling
  PUBLIC navbench_feudalnav ${OpenCV_LIBS}
  PRIVATE navbench_warnings)
