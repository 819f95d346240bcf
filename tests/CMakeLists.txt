find_package(GTest REQUIRED)
include(GoogleTest)

# The folders mirror src/'s layers (docs/architecture.md): one file per source file, the paper's and the
# tool's whole-run claims in scenarios/, the helpers in support/. All in one executable, which links once.
add_executable(tubeswarm_tests
  architecture_test.cpp
  base/file_system_test.cpp
  base/interrupt_test.cpp
  base/neighbors_test.cpp
  base/process_test.cpp
  cli/export_geometry_test.cpp
  cli/main_test.cpp
  cli/plots_test.cpp
  cli/render_test.cpp
  cli/sweep_test.cpp
  engine/box2d_timer_test.cpp
  engine/consensus_test.cpp
  engine/controller_test.cpp
  engine/controllers/decentralized_test.cpp
  engine/density_test.cpp
  engine/inflow_test.cpp
  engine/metrics_test.cpp
  engine/perturbation_test.cpp
  engine/physics_test.cpp
  engine/robot_model_test.cpp
  engine/robotarium_test.cpp
  engine/safety_filter_test.cpp
  engine/safety_test.cpp
  engine/sections_test.cpp
  engine/simulation_test.cpp
  engine/swarm_test.cpp
  load/expression_test.cpp
  load/inflow_reader_test.cpp
  load/preflight_test.cpp
  load/placement_reader_test.cpp
  load/scene_loader_test.cpp
  load/tube_reader_test.cpp
  load/yaml_reader_test.cpp
  render/camera_test.cpp
  render/colour_map_test.cpp
  render/font_test.cpp
  render/frame_renderer_test.cpp
  render/image_test.cpp
  render/label_placement_test.cpp
  render/preview_test.cpp
  render/recording_test.cpp
  render/video_encoder_test.cpp
  run/bench_test.cpp
  run/output_test.cpp
  scenarios/determinism_test.cpp
  scenarios/gallery_test.cpp
  scenarios/safety_scenario_test.cpp
  scenarios/scale_test.cpp
  scenarios/traffic_test.cpp
  scenarios/scenario_test.cpp
  sweep/aggregate_test.cpp
  sweep/statistics_test.cpp
  sweep/sweep_plan_test.cpp
  sweep/sweep_spec_test.cpp
  trajectories/trajectory_file_test.cpp
  tube/barrier_test.cpp
  tube/curve_test.cpp
  tube/tube_test.cpp
  tube/walls_test.cpp
  tube/width_test.cpp
)
# allocation_test replaces the global operator new, so it is an executable of its own.
add_executable(allocation_test scenarios/allocation_test.cpp)
# slurm_test needs the test cluster, which the fixture below starts: an executable of its own, so that only
# its tests require the fixture.
add_executable(slurm_test sweep/slurm_executor_test.cpp)
# plugin_test loads controller plugins: the example of docs/examples/plugin_controller, built on its own by the
# fixture below as a user would build it, and the test plugins of tests/plugins.
add_executable(plugin_test engine/controllers/plugin_test.cpp)
target_link_libraries(tubeswarm_tests PRIVATE tubeswarm_sweep)
# What nearly every test file includes, parsed once per build folder instead of once per file: GoogleTest's
# macros, Eigen and the JSON library are most of each file's compile time.
target_precompile_headers(tubeswarm_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <nlohmann/json.hpp> <filesystem>
                          <string> <vector>)

# box2d: for Box2dTimer, which steps a bare b2World.
target_link_libraries(tubeswarm_tests PRIVATE tubeswarm_render box2d::box2d)
# Mesa's own one-time allocations are not ours to fix (tests/lsan.supp); the executables the tests start
# inherit the setting.
set(test_environment "")
if(TUBESWARM_SANITIZE)
  set(test_environment "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
endif()
foreach(target tubeswarm_tests allocation_test slurm_test plugin_test)
  target_link_libraries(${target} PRIVATE tubeswarm_core GTest::gtest_main nlohmann_json::nlohmann_json yaml-cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${target} PRIVATE
    TUBESWARM_EXE="$<TARGET_FILE:tubeswarm>"
    TUBESWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${target} tubeswarm)
endforeach()
gtest_discover_tests(tubeswarm_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "${test_environment}")
gtest_discover_tests(allocation_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "${test_environment}")

# A real single-node Slurm cluster for slurm_test (tools/slurm_cluster.sh): started before its tests, stopped
# after them, each build folder its own. If it cannot start, the tests that need it are not run and CTest
# fails, with the daemons' logs in the setup's output.
set(slurm_dir ${CMAKE_CURRENT_BINARY_DIR}/slurm-cluster)
add_test(NAME slurm_cluster_start COMMAND ${PROJECT_SOURCE_DIR}/tools/slurm_cluster.sh start ${slurm_dir})
add_test(NAME slurm_cluster_stop COMMAND ${PROJECT_SOURCE_DIR}/tools/slurm_cluster.sh stop ${slurm_dir})
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster TIMEOUT 60)
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster TIMEOUT 60)
# The cluster's slurm.conf is compiled in (a second ENVIRONMENT entry would not survive gtest_discover_tests'
# list handling); the tests export it as SLURM_CONF for the commands they start.
target_compile_definitions(slurm_test PRIVATE TUBESWARM_SLURM_CONF="${slurm_dir}/slurm.conf")
gtest_discover_tests(slurm_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED slurm_cluster
                     ENVIRONMENT "${test_environment}")

# Controller plugins (src/engine/controller_api.hpp): three test plugins, built here, and the documented example,
# built by its own CMakeLists.txt with this build's compiler, the way its README says.
foreach(plugin copy_baseline wrong_version no_entry hostile config_echo)
  add_library(test_plugin_${plugin} MODULE plugins/${plugin}.cpp)
  target_include_directories(test_plugin_${plugin} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  add_dependencies(plugin_test test_plugin_${plugin})
  target_compile_definitions(plugin_test PRIVATE TEST_PLUGIN_${plugin}="$<TARGET_FILE:test_plugin_${plugin}>")
endforeach()
# The Slurm tests' task whose worker fails after its runs uses the hostile plugin too.
add_dependencies(slurm_test test_plugin_hostile)
target_compile_definitions(slurm_test PRIVATE TEST_PLUGIN_hostile="$<TARGET_FILE:test_plugin_hostile>")
set(plugin_example_dir ${CMAKE_CURRENT_BINARY_DIR}/plugin_controller)
add_test(NAME plugin_example_build
         COMMAND sh -c "${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/docs/examples/plugin_controller -B ${plugin_example_dir} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} > ${plugin_example_dir}.log 2>&1 && ${CMAKE_COMMAND} --build ${plugin_example_dir} >> ${plugin_example_dir}.log 2>&1 || { cat ${plugin_example_dir}.log; exit 1; }")
set_tests_properties(plugin_example_build PROPERTIES FIXTURES_SETUP plugin_example TIMEOUT 120)
target_compile_definitions(plugin_test PRIVATE EXAMPLE_PLUGIN="${plugin_example_dir}/libsoft_saturation.so")
gtest_discover_tests(plugin_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED plugin_example
                     ENVIRONMENT "${test_environment}")
