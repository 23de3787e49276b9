# navbench_metrics: Success/SPL, episode records, the run log, aggregation,
# paper-layout tables. Depends on core only: no Bullet, GL, OpenCV or navbench_sim.

# Embed the published results so the binary needs no source tree at run time.
set(NAVBENCH_PAPER_RESULTS_FILE ${CMAKE_CURRENT_SOURCE_DIR}/data/paper_results.csv)
file(READ ${NAVBENCH_PAPER_RESULTS_FILE} NAVBENCH_PAPER_RESULTS_CSV)
configure_file(PaperResultsData.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/PaperResultsData.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${NAVBENCH_PAPER_RESULTS_FILE})

add_library(navbench_metrics
  EpisodeResult.cpp
  Spl.cpp
  RunLog.cpp
  Aggregate.cpp
  Table.cpp
  PaperResults.cpp
  Summary.cpp
  Failures.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/PaperResultsData.cpp
)
navbench_include_root(navbench_metrics metrics)
target_link_libraries(navbench_metrics
  PUBLIC navbench_core
  PRIVATE navbench_warnings nlohmann_json::nlohmann_json Threads::Threads)
