# navbench_bc: the behaviour-cloning baselines' torch-free parts (registry
# entries, presets, the metric map). Their networks, training and models
# live in navbench_bc_torch, linked into the torch plugin only.
add_library(navbench_bc
  BcConfig.cpp
  MetricMap.cpp
)
target_link_libraries(navbench_bc
  PUBLIC navbench_agents navbench_demos ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE navbench_warnings)
if(NAVBENCH_TORCH)
  add_library(navbench_bc_torch
    BcNets.cpp
    BcTraining.cpp
    BcAgent.cpp
  )
  target_link_libraries(navbench_bc_torch
    PUBLIC navbench_bc navbench_feudalnav_hlm
    PRIVATE navbench_warnings)
endif()
