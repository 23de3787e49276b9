# navbench_nav: navigation geometry (navigable space, exact free space, OMPL
# geodesic, shortest-path follower). Knows nothing of episodes.
add_library(navbench_nav
  NavigableSpace.cpp
  FreeSpace.cpp
  RegionGeometry.cpp
  GridGeometry.cpp
  RasterReference.cpp
  VisibilityGraph.cpp
  Geodesic.cpp
  ShortestPathFollower.cpp
)
navbench_include_root(navbench_nav nav)
target_include_directories(navbench_nav PRIVATE ${OMPL_INCLUDE_DIRS} ${POLYCLIPPING_INCLUDE_DIR})
target_link_libraries(navbench_nav
  PUBLIC navbench_sim
  PRIVATE navbench_warnings ${OMPL_LIBRARIES} ${POLYCLIPPING_LIBRARY} Boost::system Boost::filesystem
          Boost::serialization)
