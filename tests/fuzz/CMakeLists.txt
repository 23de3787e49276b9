# Fuzz targets, one per input format. Each builds twice over:
#  - fuzz_replay_<name>: the target with ReplayMain.cpp, in every build, and a
#    ctest over tests/data/fuzz/<name>/ (its seeds and every input a fuzzer
#    once failed on, kept as regression tests);
#  - fuzz_<name>: the libFuzzer binary, with -DNAVBENCH_FUZZ=ON under clang
#    (scripts/fuzz.sh runs them).
set(NAVBENCH_FUZZ_DATA ${PROJECT_SOURCE_DIR}/tests/data/fuzz)
function(navbench_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  set(defs NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NAVBENCH_FUZZ_DATA="${NAVBENCH_FUZZ_DATA}")
  add_executable(fuzz_replay_${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/ReplayMain.cpp)
  foreach(t fuzz_replay_${name})
    target_link_libraries(${t} PRIVATE navbench_warnings ${ARG_LIBS})
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(${t} PRIVATE ${defs})
  endforeach()
  if(NAVBENCH_BUILD_TESTS)
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${NAVBENCH_FUZZ_DATA}/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  if(NAVBENCH_FUZZ)
    add_executable(fuzz_${name} ${src})
    target_link_libraries(fuzz_${name} PRIVATE navbench_warnings ${ARG_LIBS})
    target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(fuzz_${name} PRIVATE ${defs})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

navbench_fuzz_target(mesh LIBS navbench_scenes navbench_sim)
navbench_fuzz_target(episodes LIBS navbench_episodes)
navbench_fuzz_target(demos LIBS navbench_demos)
navbench_fuzz_target(agent_config LIBS navbench_agents navbench_feudalnav navbench_bc navbench_sling navbench_nrns navbench_ddppo)
navbench_fuzz_target(run_dir_resume LIBS navbench_eval navbench_metrics)
navbench_fuzz_target(sim_config LIBS navbench_eval)
if(NAVBENCH_TORCH)
  navbench_fuzz_target(model LIBS navbench_feudalnav_tiers navbench_bc_torch navbench_nrns_torch navbench_ddppo_torch)
endif()
