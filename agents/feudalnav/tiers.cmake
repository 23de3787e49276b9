# navbench_feudalnav_tiers: FeudalNav's mid- and low-level torch code (WayNet,
# the Cl worker, their training, the agent's model), linked into the torch
# plugin only (apps/CMakeLists.txt).
if(NAVBENCH_TORCH)
  add_library(navbench_feudalnav_tiers
    ${CMAKE_CURRENT_LIST_DIR}/FeudalNavNets.cpp
    ${CMAKE_CURRENT_LIST_DIR}/FeudalNavTraining.cpp
    ${CMAKE_CURRENT_LIST_DIR}/FeudalNavAgent.cpp
  )
  target_link_libraries(navbench_feudalnav_tiers
    PUBLIC navbench_feudalnav_hlm
    PRIVATE navbench_warnings)
endif()
