# navbench_feudalnav_hlm: the high-level manager's torch code (SMoG, MoCo,
# the features, the imitator; HlmTraining.h), linked into the torch plugin
# only (apps/CMakeLists.txt).
if(NAVBENCH_TORCH)
  add_library(navbench_feudalnav_hlm
    ${CMAKE_CURRENT_LIST_DIR}/Contrastive.cpp
    ${CMAKE_CURRENT_LIST_DIR}/HlmTraining.cpp
    ${CMAKE_CURRENT_LIST_DIR}/TorchIo.cpp
  )
  target_link_libraries(navbench_feudalnav_hlm
    PUBLIC navbench_feudalnav navbench_feudalnav_maps navbench_learn
    PRIVATE navbench_warnings)
endif()
