# navbench_sling: SLING's last mile (torch-free): the wrapper that drives to
# the goal camera's pose (perception/GoalPose.h) around any registered agent
# ("<agent>+sling").
add_library(navbench_sling
  LastMile.cpp
)
target_link_libraries(navbench_sling
  PUBLIC navbench_agents navbench_perception ${OpenCV_LIBS}
  PRIVATE navbench_warnings)
