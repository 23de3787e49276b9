# navbench_feudalnav_tiers: FeudalNav's torch runtime (WayNet, the Cl worker,
# the isomap imitator, the agent's model), linked into the torch plugin only
# (apps/CMakeLists.txt).
if(NAVBENCH_TORCH)
  add_library(navbench_feudalnav_tiers
    ${CMAKE_CURRENT_LIST_DIR}/FeudalNavNets.cpp
    ${CMAKE_CURRENT_LIST_DIR}/ImitatorNet.cpp
    ${CMAKE_CURRENT_LIST_DIR}/FeudalNavAgent.cpp
  )
  target_link_libraries(navbench_feudalnav_tiers
    PUBLIC navbench_feudalnav navbench_feudalnav_maps navbench_learn
    PRIVATE navbench_warnings)
endif()
