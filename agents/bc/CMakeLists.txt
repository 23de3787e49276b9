# navbench_bc: the behaviour-cloning baselines' torch-free parts (registry
# entries, presets, the metric map). Their networks and models live in
# navbench_bc_torch, their training in navbench_bc_train (train/); both are
# linked into the torch plugin only. The frozen encoder is learn/'s
# LatentEncoder, the one FeudalNav's high-level manager trains.
add_library(navbench_bc
  BcConfig.cpp
  BcManifest.cpp
  MetricMap.cpp
)
target_link_libraries(navbench_bc
  PUBLIC navbench_agents navbench_learn_headers ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE navbench_warnings)
if(NAVBENCH_TORCH)
  add_library(navbench_bc_torch
    BcNets.cpp
    BcAgent.cpp
  )
  target_link_libraries(navbench_bc_torch
    PUBLIC navbench_bc navbench_learn
    PRIVATE navbench_warnings)
  add_library(navbench_bc_train train/BcTraining.cpp train/BcPlugin.cpp)
  target_link_libraries(navbench_bc_train
    PUBLIC navbench_bc_torch navbench_demos CLI11::CLI11
    PRIVATE navbench_warnings)
  target_compile_definitions(navbench_bc_train PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  navbench_torch_plugin_part(TARGET navbench_bc_train REGISTER navbench::bc::registerBcPlugin
    HEADER agents/bc/train/BcPlugin.h)
endif()
