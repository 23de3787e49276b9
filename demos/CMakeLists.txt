# navbench_demos: point-click exploration demonstrations in the train homes
# (the click expert, its seen map, trajectory files, their click heat map
# and LAVN-layout image export, the contact sheet of one trajectory), and
# shortest-path walks of image-goal episodes made in the train homes, and
# the train homes themselves
# (TrainHomes.h: every training and calibration path loads them there, and a
# test home is refused by its mesh hash).
add_library(navbench_demos
  SeenMap.cpp
  ClickExpert.cpp
  Trajectory.cpp
  DemoGenerator.cpp
  FrameLoader.cpp
  ClickHeatmap.cpp
  LavnExport.cpp
  ShortestPathDemos.cpp
  TrainHomes.cpp
  DemoSheet.cpp
)
navbench_include_root(navbench_demos demos)
target_link_libraries(navbench_demos
  PUBLIC navbench_nav navbench_agents navbench_sim navbench_episodes navbench_scenes
  PRIVATE navbench_warnings nlohmann_json::nlohmann_json)
