# navbench_feudalnav_maps: FeudalNav's torch-free high-level pieces, the
# landmark Isomap of the training features and the memory proxy map.
add_library(navbench_feudalnav_maps
  ${CMAKE_CURRENT_LIST_DIR}/TopEigenpairs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/LandmarkIsomap.cpp
  ${CMAKE_CURRENT_LIST_DIR}/MemoryProxyMap.cpp
)
target_link_libraries(navbench_feudalnav_maps
  PUBLIC navbench_agents Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE navbench_warnings)
