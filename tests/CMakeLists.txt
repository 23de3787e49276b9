find_package(GTest REQUIRED)
include(GoogleTest)

# navbench_add_test(NAME src... LIBS lib...) builds one gtest binary and
# registers each of its tests with CTest. Tests find fixtures via
# NAVBENCH_TEST_DATA (tests/data) and the CLI via NAVBENCH_CLI.
function(navbench_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE navbench_warnings ${ARG_LIBS} GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    NAVBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    NAVBENCH_CLI="$<TARGET_FILE:navbench>")
  add_dependencies(${name} navbench)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

navbench_add_test(test_pose sim/test_pose.cpp LIBS navbench_sim)
navbench_add_test(test_mesh_loader scenes/test_mesh_loader.cpp LIBS navbench_scenes)
