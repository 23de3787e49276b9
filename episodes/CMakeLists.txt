# navbench_episodes: navigable space, OMPL geodesic, episodes, datasets, follower.
add_library(navbench_episodes
  NavigableSpace.cpp
  GridGeometry.cpp
  VisibilityGraph.cpp
  Geodesic.cpp
  Episode.cpp
  Dataset.cpp
  DatasetValidation.cpp
  DatasetStats.cpp
  ShortestPathFollower.cpp
  EpisodeGenerator.cpp
)
target_include_directories(navbench_episodes PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(navbench_episodes
  PUBLIC navbench_sim
  PRIVATE navbench_warnings ${OMPL_LIBRARIES} Boost::system Boost::filesystem Boost::serialization
          Threads::Threads)
# Episode datasets: gzip'd JSON (zlib, nlohmann-json).
target_link_libraries(navbench_episodes PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)
