# navbench_ddppo: the DD-PPO baseline's torch-free parts (presets, manifest,
# registry entry). Its network and agent live in navbench_ddppo_torch, its
# trainer (PPO over eval::VectorEnv) in navbench_ddppo_train (train/); both
# are linked into the torch plugin only.
add_library(navbench_ddppo DdppoConfig.cpp)
target_link_libraries(navbench_ddppo
  PUBLIC navbench_agents nlohmann_json::nlohmann_json
  PRIVATE navbench_warnings)
if(NAVBENCH_TORCH)
  add_library(navbench_ddppo_torch DdppoNet.cpp DdppoAgent.cpp)
  target_link_libraries(navbench_ddppo_torch
    PUBLIC navbench_ddppo navbench_learn ${OpenCV_LIBS}
    PRIVATE navbench_warnings)
  add_library(navbench_ddppo_train train/Ppo.cpp train/LearningCurve.cpp train/DdppoTraining.cpp train/CurveFigure.cpp train/DdppoPlugin.cpp)
  target_link_libraries(navbench_ddppo_train
    PUBLIC navbench_ddppo_torch navbench_eval navbench_demos CLI11::CLI11
    PRIVATE navbench_warnings)
  target_compile_definitions(navbench_ddppo_train PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  navbench_torch_plugin_part(TARGET navbench_ddppo_train REGISTER navbench::ddppo::registerDdppoPlugin
    HEADER agents/ddppo/train/DdppoPlugin.h)
endif()
