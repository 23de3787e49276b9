# navbench_nrns: the NRNS baseline's torch-free parts (ghost nodes from the
# agent's own depth; the planner is agents/GridDistance.h).
add_library(navbench_nrns
  Ghosts.cpp
)
target_link_libraries(navbench_nrns
  PUBLIC navbench_agents ${OpenCV_LIBS}
  PRIVATE navbench_warnings)
