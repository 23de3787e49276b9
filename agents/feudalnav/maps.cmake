# navbench_feudalnav_maps: FeudalNav's torch-free high-level pieces, the
# landmark Isomap of the training features, the memory proxy map, and the
# configuration and inputs of the lower tiers (FeudalNavConfig.h, WayNetView.h).
add_library(navbench_feudalnav_maps
  ${CMAKE_CURRENT_LIST_DIR}/TopEigenpairs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LandmarkIsomap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MemoryProxyMap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FeudalNavConfig.cpp
  ${CMAKE_CURRENT_LIST_DIR}/WayNetView.cpp
  ${CMAKE_CURRENT_LIST_DIR}/AreaResize.cpp
)
target_link_libraries(navbench_feudalnav_maps
  PUBLIC navbench_agents Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE navbench_perception navbench_warnings)
