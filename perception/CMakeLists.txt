# navbench_perception: what several agents share from OpenCV (FeudalNav's goal
# check and clusters, SLING's last mile, the BC rows with SLING): keypoint
# matching (ORB/SIFT, USAC F/H, the distance kernels) and the relative pose of
# a goal camera from matches, depth and PnP.
add_library(navbench_perception
  DescriptorDistance.cpp
  KeypointMatcher.cpp
  GmsFilter.cpp
  GoalPose.cpp
)
navbench_include_root(navbench_perception perception)
target_link_libraries(navbench_perception
  PUBLIC navbench_core navbench_sim ${OpenCV_LIBS} Eigen3::Eigen
  PRIVATE navbench_warnings)
