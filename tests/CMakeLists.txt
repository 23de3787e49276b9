find_package(GTest REQUIRED)
include(GoogleTest)

# navbench_add_test(NAME [CLI] [FIXTURE F] [TIMEOUT S] src... LIBS lib...) builds one
# gtest binary and registers each of its tests with CTest (requiring CTest
# fixture F when given). Tests find fixtures via
# NAVBENCH_TEST_DATA (tests/data) and the CLI via NAVBENCH_CLI; only tests
# marked CLI depend on the navbench executable being built first.
function(navbench_add_test name)
  cmake_parse_arguments(ARG "CLI" "FIXTURE;TIMEOUT" "LIBS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE navbench_warnings ${ARG_LIBS} GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    NAVBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    NAVBENCH_CLI="$<TARGET_FILE:navbench>")
  if(ARG_CLI)
    add_dependencies(${name} navbench)
  endif()
  set(fixture)
  if(ARG_FIXTURE)
    set(fixture FIXTURES_REQUIRED ${ARG_FIXTURE})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT ${ARG_TIMEOUT} ${fixture})
endfunction()

navbench_add_test(test_core core/test_core.cpp LIBS navbench_core)
navbench_add_test(test_json core/test_json.cpp LIBS navbench_core)
navbench_add_test(test_crash_report core/test_crash_report.cpp LIBS navbench_core)
# Layering: includes between our libraries follow the table in
# scripts/check_layering.cmake. The source tree must pass; the fixture trees
# check the checker (tests/layering/check_fixture.cmake asserts exit status
# and output together).
set(NAVBENCH_LAYERING_CHECK ${PROJECT_SOURCE_DIR}/scripts/check_layering.cmake)
add_test(NAME layering_source_tree COMMAND ${CMAKE_COMMAND}
  -DROOT=${PROJECT_SOURCE_DIR} -P ${NAVBENCH_LAYERING_CHECK})
add_test(NAME layering_detects_violation COMMAND ${CMAKE_COMMAND}
  -DCHECKER=${NAVBENCH_LAYERING_CHECK} -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/data/layering_bad
  -DEXPECT=fail -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_fixture.cmake)
add_test(NAME layering_accepts_allowed COMMAND ${CMAKE_COMMAND}
  -DCHECKER=${NAVBENCH_LAYERING_CHECK} -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/data/layering_good
  -DEXPECT=pass -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_fixture.cmake)
set_tests_properties(layering_source_tree layering_detects_violation layering_accepts_allowed
  PROPERTIES LABELS layering TIMEOUT 60)

# Committed results, models and configs: no machine paths; every table file
# names what made it and cites the shipped models' manifest hashes.
navbench_add_test(test_committed_files results/test_committed_files.cpp LIBS navbench_core)
target_compile_definitions(test_committed_files PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
navbench_add_test(test_stage_pipeline apps/test_stage_pipeline.cpp LIBS navbench_pipeline)
navbench_add_test(test_pose sim/test_pose.cpp LIBS navbench_sim)
navbench_add_test(test_collision_world sim/test_collision_world.cpp LIBS navbench_sim navbench_scenes)
navbench_add_test(test_simulator_motion sim/test_simulator_motion.cpp LIBS navbench_sim navbench_scenes)
navbench_add_test(test_motion_noise sim/test_motion_noise.cpp LIBS navbench_sim navbench_scenes)
navbench_add_test(test_cmd_render CLI sim/test_cmd_render.cpp LIBS navbench_sim)
navbench_add_test(test_renderer sim/test_renderer.cpp LIBS navbench_sim navbench_scenes)
navbench_add_test(test_mesh_loader scenes/test_mesh_loader.cpp LIBS navbench_scenes)
navbench_add_test(test_textures scenes/test_textures.cpp LIBS navbench_scenes)
navbench_add_test(test_home_generator scenes/test_home_generator.cpp LIBS navbench_scenes)
navbench_add_test(test_home_golden scenes/test_home_golden.cpp LIBS navbench_scenes)
navbench_add_test(test_mesh_exporter scenes/test_mesh_exporter.cpp LIBS navbench_scenes)
navbench_add_test(test_scene_set scenes/test_scene_set.cpp LIBS navbench_scenes)
navbench_add_test(test_top_down scenes/test_top_down.cpp LIBS navbench_scenes)
navbench_add_test(test_cmd_scenes CLI scenes/test_cmd_scenes.cpp LIBS navbench_scenes)
navbench_add_test(test_home_views scenes/test_home_views.cpp LIBS navbench_sim navbench_scenes)
navbench_add_test(test_agent_registry agents/test_agent_registry.cpp LIBS navbench_agents)
navbench_add_test(test_det_worker agents/test_det_worker.cpp LIBS navbench_agents)
navbench_add_test(test_isomap agents/test_landmark_isomap.cpp LIBS navbench_feudalnav_maps)
navbench_add_test(test_memory_proxy_map agents/test_memory_proxy_map.cpp LIBS navbench_feudalnav_maps)
navbench_add_test(test_area_resize agents/test_area_resize.cpp LIBS navbench_feudalnav_maps)
navbench_add_test(test_keypoint_matcher perception/test_keypoint_matcher.cpp LIBS navbench_feudalnav)
navbench_add_test(test_feudalnav_tiers agents/test_feudalnav_tiers.cpp LIBS navbench_feudalnav)
navbench_add_test(test_goal_thresholds agents/test_goal_thresholds.cpp LIBS navbench_feudalnav)
navbench_add_test(test_feudalnav_manifest agents/test_feudalnav_manifest.cpp LIBS navbench_feudalnav nlohmann_json::nlohmann_json)
target_compile_definitions(test_feudalnav_manifest PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
navbench_add_test(test_hlm_manifest agents/test_hlm_manifest.cpp LIBS navbench_feudalnav nlohmann_json::nlohmann_json)
target_compile_definitions(test_hlm_manifest PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
navbench_add_test(test_waynet_manifest agents/test_waynet_manifest.cpp LIBS navbench_feudalnav nlohmann_json::nlohmann_json)
target_compile_definitions(test_waynet_manifest PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
navbench_add_test(test_goal_pose perception/test_goal_pose.cpp LIBS navbench_perception navbench_scenes)
navbench_add_test(test_gms_filter perception/test_gms_filter.cpp LIBS navbench_perception)
navbench_add_test(test_sling_last_mile agents/test_sling_last_mile.cpp LIBS navbench_sling navbench_scenes)
navbench_add_test(test_bc agents/test_bc.cpp LIBS navbench_bc navbench_demos navbench_scenes)
navbench_add_test(test_bc_manifest agents/test_bc_manifest.cpp LIBS navbench_bc nlohmann_json::nlohmann_json)
target_compile_definitions(test_bc_manifest PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
navbench_add_test(test_click_expert demos/test_click_expert.cpp LIBS navbench_demos navbench_scenes)
navbench_add_test(test_demos CLI demos/test_demos.cpp LIBS navbench_demos navbench_scenes nlohmann_json::nlohmann_json)
# Frame loading and training read the quick demonstration set: the
# demos_quick_data fixture generates it once, through the CLI, into the build tree.
set(NAVBENCH_DEMOS_DATA ${CMAKE_CURRENT_BINARY_DIR}/demos_quick_data)
add_test(NAME demos_quick_data COMMAND ${CMAKE_COMMAND} -DNAVBENCH=$<TARGET_FILE:navbench>
  -DOUT=${NAVBENCH_DEMOS_DATA} -P ${CMAKE_CURRENT_SOURCE_DIR}/demos/make_quick_demos.cmake)
set_tests_properties(demos_quick_data PROPERTIES FIXTURES_SETUP demos_quick TIMEOUT 600)
function(navbench_add_demos_test name)
  navbench_add_test(${name} CLI FIXTURE demos_quick ${ARGN})
  target_compile_definitions(${name} PRIVATE NAVBENCH_DEMOS_DATA="${NAVBENCH_DEMOS_DATA}")
endfunction()
navbench_add_demos_test(test_frame_loader demos/test_frame_loader.cpp LIBS navbench_demos navbench_scenes)
navbench_add_demos_test(test_cmd_hlm agents/test_cmd_hlm.cpp LIBS nlohmann_json::nlohmann_json)
navbench_add_demos_test(test_nrns_data agents/test_nrns_data.cpp LIBS navbench_nrns_labels navbench_scenes)
if(NAVBENCH_TORCH)
  navbench_add_test(test_learn learn/test_learn.cpp LIBS navbench_learn)
  navbench_add_demos_test(test_trainer learn/test_trainer.cpp LIBS navbench_feudalnav_train navbench_scenes)
  navbench_add_test(test_contrastive learn/test_contrastive.cpp LIBS navbench_feudalnav_train)
  navbench_add_test(test_feudalnav_nets agents/test_feudalnav_nets.cpp LIBS navbench_feudalnav_train)
  navbench_add_test(test_nrns_gcn agents/test_nrns_gcn.cpp LIBS navbench_nrns_torch)
  navbench_add_test(test_nrns_fit agents/test_nrns_fit.cpp LIBS navbench_nrns_train)
  navbench_add_test(test_feudalnav_train agents/test_feudalnav_train.cpp LIBS navbench_feudalnav_train navbench_scenes)
  target_compile_definitions(test_feudalnav_train PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  navbench_add_demos_test(test_cmd_train_hlm agents/test_cmd_train_hlm.cpp LIBS nlohmann_json::nlohmann_json)
  navbench_add_demos_test(test_bc_train agents/test_bc_train.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_bc_train PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  navbench_add_demos_test(test_nrns_train agents/test_nrns_train.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_nrns_train PRIVATE NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
navbench_add_test(test_metrics metrics/test_spl.cpp metrics/test_episode_result.cpp
  metrics/test_run_log.cpp metrics/test_table.cpp metrics/test_paper_results.cpp metrics/test_failures.cpp
  LIBS navbench_metrics nlohmann_json::nlohmann_json)
navbench_add_test(test_cmd_table CLI metrics/test_cmd_table.cpp
  LIBS navbench_metrics nlohmann_json::nlohmann_json)
navbench_add_test(test_dataset CLI episodes/test_dataset.cpp LIBS navbench_episodes)
navbench_add_test(test_episode_generator episodes/test_episode_generator.cpp LIBS navbench_episodes navbench_scenes)
navbench_add_test(test_episode_golden episodes/test_episode_golden.cpp LIBS navbench_episodes navbench_scenes)
navbench_add_test(test_grid_distance agents/test_grid_distance.cpp LIBS navbench_agents)
navbench_add_test(test_nrns_ghosts agents/test_nrns_ghosts.cpp LIBS navbench_nrns)
navbench_add_test(test_nrns_graph agents/test_nrns_graph.cpp LIBS navbench_nrns navbench_scenes)
navbench_add_test(test_nrns_graph_tensors agents/test_nrns_graph_tensors.cpp LIBS navbench_nrns navbench_scenes)
navbench_add_test(test_nrns_labels agents/test_nrns_labels.cpp agents/test_nrns_samples.cpp LIBS navbench_nrns_labels)
navbench_add_test(test_nrns_policy agents/test_nrns_policy.cpp LIBS navbench_nrns navbench_nav navbench_scenes)
navbench_add_test(test_nrns_local_nav agents/test_nrns_local_nav.cpp LIBS navbench_nrns navbench_sim navbench_scenes)
navbench_add_test(test_shortest_path_follower nav/test_shortest_path_follower.cpp LIBS navbench_nav navbench_episodes navbench_scenes)
navbench_add_test(test_navigable_space CLI nav/test_navigable_space.cpp LIBS navbench_nav navbench_episodes navbench_scenes)
navbench_add_test(test_geodesic nav/test_geodesic.cpp LIBS navbench_nav navbench_episodes)
navbench_add_test(test_free_space nav/test_free_space.cpp LIBS navbench_nav navbench_scenes)

# Evaluator tests run on the quick preset over 3 test homes: the
# eval_quick_data fixture generates it once, through the CLI, into the build tree.
set(NAVBENCH_EVAL_DATA ${CMAKE_CURRENT_BINARY_DIR}/eval_quick_data)
add_test(NAME eval_quick_data COMMAND ${CMAKE_COMMAND} -DNAVBENCH=$<TARGET_FILE:navbench>
  -DOUT=${NAVBENCH_EVAL_DATA} -P ${CMAKE_CURRENT_SOURCE_DIR}/eval/make_quick_data.cmake)
set_tests_properties(eval_quick_data PROPERTIES FIXTURES_SETUP eval_quick TIMEOUT 600)
add_executable(test_eval eval/test_eval.cpp)
target_include_directories(test_eval PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_eval PRIVATE navbench_warnings navbench_eval nlohmann_json::nlohmann_json
  GTest::gtest_main Threads::Threads)
target_compile_definitions(test_eval PRIVATE NAVBENCH_CLI="$<TARGET_FILE:navbench>"
  NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}")
add_dependencies(test_eval navbench)
gtest_discover_tests(test_eval DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED eval_quick)
# scripts/committed-run.sh: a run kept in git between sittings, saved, restored and resumed.
add_test(NAME committed_run_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_committed_run.sh
  $<TARGET_FILE:navbench> ${NAVBENCH_EVAL_DATA})
set_tests_properties(committed_run_script PROPERTIES FIXTURES_REQUIRED eval_quick TIMEOUT 300)
# scripts/paper-tables.sh: a table run stopped by TERM, then resumed from its saved
# records. Its second row is bc_gru, which needs the torch agents.
if(NAVBENCH_TORCH)
  add_test(NAME paper_tables_script COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_paper_tables.sh
    $<TARGET_FILE:navbench>)
  set_tests_properties(paper_tables_script PROPERTIES TIMEOUT 300)
endif()
add_executable(test_trajectories eval/test_trajectories.cpp)
target_include_directories(test_trajectories PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_trajectories PRIVATE navbench_warnings navbench_eval nlohmann_json::nlohmann_json
  GTest::gtest_main Threads::Threads)
target_compile_definitions(test_trajectories PRIVATE NAVBENCH_CLI="$<TARGET_FILE:navbench>"
  NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}")
add_dependencies(test_trajectories navbench)
gtest_discover_tests(test_trajectories DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED eval_quick)
navbench_add_test(test_episode_protocol eval/test_episode_protocol.cpp LIBS navbench_eval navbench_scenes)
# The HTML report, rendered by headless Chromium where it is installed, and
# evaluation across MPI ranks (skipped where mpirun is missing).
navbench_add_test(test_report CLI FIXTURE eval_quick eval/test_report.cpp LIBS navbench_eval nlohmann_json::nlohmann_json)
if(MPI_CXX_FOUND)  # the CLI has `eval --mpi`
  navbench_add_test(test_mpi CLI FIXTURE eval_quick eval/test_mpi.cpp LIBS nlohmann_json::nlohmann_json fmt::fmt)
  target_compile_definitions(test_mpi PRIVATE NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}"
    NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
target_compile_definitions(test_report PRIVATE NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}")
navbench_add_test(test_soak CLI FIXTURE eval_quick eval/test_soak.cpp LIBS navbench_eval nlohmann_json::nlohmann_json)
target_compile_definitions(test_soak PRIVATE NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}")
navbench_add_test(test_sim_settings CLI FIXTURE eval_quick eval/test_sim_settings.cpp LIBS navbench_eval yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(test_sim_settings PRIVATE NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}"
  NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(NAVBENCH_TORCH)
  # The shipped FeudalNav weights on the quick test episodes.
  navbench_add_test(test_feudalnav_agent CLI FIXTURE eval_quick agents/test_feudalnav_agent.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_feudalnav_agent PRIVATE NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}"
    NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The shipped NRNS model, likewise.
  navbench_add_test(test_nrns_agent CLI FIXTURE eval_quick agents/test_nrns_agent.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_nrns_agent PRIVATE NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}"
    NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The shipped BC baselines, likewise.
  navbench_add_test(test_bc_agents CLI FIXTURE eval_quick agents/test_bc_agents.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_bc_agents PRIVATE NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}"
    NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # DD-PPO's arithmetic, environment and trainer (its test-home refusal reads the fixture).
  # The whole paper retrained on the quick presets (reproduce --retrain), killed and resumed.
  navbench_add_test(test_retrain CLI TIMEOUT 900 apps/test_retrain.cpp LIBS nlohmann_json::nlohmann_json)
  navbench_add_test(test_ddppo FIXTURE eval_quick agents/test_ddppo.cpp LIBS navbench_ddppo_train navbench_scenes)
  target_compile_definitions(test_ddppo PRIVATE NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}")
  # The shipped DD-PPO policy, likewise.
  navbench_add_test(test_ddppo_agent CLI FIXTURE eval_quick agents/test_ddppo_agent.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_ddppo_agent PRIVATE NAVBENCH_EVAL_DATA="${NAVBENCH_EVAL_DATA}"
    NAVBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The Python module under pytest (python/tests), on the quick evaluation data.
if(NAVBENCH_PY)
  add_test(NAME python_module COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python_module PROPERTIES FIXTURES_REQUIRED "eval_quick;demos_quick" TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;NAVBENCH_CLI=$<TARGET_FILE:navbench>;NAVBENCH_EVAL_DATA=${NAVBENCH_EVAL_DATA};NAVBENCH_DEMOS_DATA=${NAVBENCH_DEMOS_DATA}")
endif()
add_subdirectory(fuzz)
