# navbench_eval: the evaluator (batches on threads, scene cache, run
# directories, benchmark data, pictures), linked by the CLI and by tests.
add_library(navbench_eval STATIC
  BenchmarkData.cpp
  HtmlReport.cpp
  Evaluator.cpp
  EpisodeProtocol.cpp
  EvalRun.cpp
  MapOverlay.cpp
  RunDirectory.cpp
  SceneCache.cpp
  VectorEnv.cpp
  SimSettings.cpp
  Soak.cpp
  TrajectoryPicture.cpp
  TrajectoryLog.cpp
)
navbench_include_root(navbench_eval eval)
target_link_libraries(navbench_eval
  PUBLIC navbench_agents navbench_episodes navbench_metrics navbench_scenes navbench_nav navbench_sim
  PRIVATE navbench_warnings nlohmann_json::nlohmann_json yaml-cpp)
# Provenance: the revision at configure time is the fallback when git cannot
# be asked at run time; versions come from the packages CMake found.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse HEAD
  OUTPUT_VARIABLE navbench_git_revision OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT navbench_git_revision)
  set(navbench_git_revision unknown)
endif()
execute_process(COMMAND dpkg-query -W -f=\${Version} libbullet-dev
  OUTPUT_VARIABLE navbench_bullet_version OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND dpkg-query -W -f=\${Version} libegl-mesa0
  OUTPUT_VARIABLE navbench_mesa_version OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set(navbench_library_versions
  "navbench=${PROJECT_VERSION},opencv=${OpenCV_VERSION},eigen=${Eigen3_VERSION},assimp=${assimp_VERSION},ompl=${OMPL_VERSION},bullet=${navbench_bullet_version},mesa=${navbench_mesa_version},boost=${Boost_VERSION},yaml-cpp=${yaml-cpp_VERSION},nlohmann_json=${nlohmann_json_VERSION},cli11=${CLI11_VERSION},fmt=${fmt_VERSION},zlib=${ZLIB_VERSION_STRING},cmake=${CMAKE_VERSION},compiler=${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}")
set_source_files_properties(RunDirectory.cpp PROPERTIES COMPILE_DEFINITIONS
  "NAVBENCH_GIT_REVISION=\"${navbench_git_revision}\";NAVBENCH_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";NAVBENCH_LIBRARY_VERSIONS=\"${navbench_library_versions}\"")
