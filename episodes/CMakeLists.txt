# navbench_episodes: episodes, NRNS dataset files (gzip'd JSON), generation, stats,
# and the per-step record of an episode run (TrajectoryRecord.h).
add_library(navbench_episodes
  Episode.cpp
  Dataset.cpp
  DatasetValidation.cpp
  DatasetStats.cpp
  EpisodeGenerator.cpp
  TrajectoryRecord.cpp
)
navbench_include_root(navbench_episodes episodes)
target_link_libraries(navbench_episodes
  PUBLIC navbench_nav
  PRIVATE navbench_warnings ZLIB::ZLIB nlohmann_json::nlohmann_json)
