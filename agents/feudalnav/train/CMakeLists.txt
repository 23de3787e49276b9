# navbench_feudalnav_clusters: the high-level manager's keypoint clusters of
# a demonstration set (torch-free: `navbench hlm clusters` runs it without
# the plugin; `train hlm` is its first stage).
add_library(navbench_feudalnav_clusters ClusterDemos.cpp)
target_link_libraries(navbench_feudalnav_clusters
  PUBLIC navbench_feudalnav navbench_demos nlohmann_json::nlohmann_json
  PRIVATE navbench_warnings)
if(NOT NAVBENCH_TORCH)
  return()
endif()
# navbench_feudalnav_train: FeudalNav's training pipeline (torch): the HLM's
# stages (SMoG, MoCo, features, Isomap, imitator), WayNet and the Cl worker,
# the click network; linked into the torch plugin only (apps/CMakeLists.txt).
add_library(navbench_feudalnav_train
  HlmTraining.cpp
  FeudalNavTraining.cpp
  ClickTraining.cpp
  ClickScores.cpp
  GoalCalibration.cpp
  RecognitionBench.cpp
  FeudalNavPipeline.cpp
  HlmFigures.cpp
  FeudalNavPlugin.cpp
)
target_link_libraries(navbench_feudalnav_train
  PUBLIC navbench_feudalnav_tiers navbench_feudalnav_clusters navbench_demos navbench_episodes navbench_scenes navbench_nav navbench_metrics navbench_learn CLI11::CLI11
  PRIVATE navbench_warnings)
target_compile_definitions(navbench_feudalnav_train PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
navbench_torch_plugin_part(TARGET navbench_feudalnav_train REGISTER navbench::feudalnav::registerFeudalNavPlugin
  HEADER agents/feudalnav/train/FeudalNavPlugin.h)
