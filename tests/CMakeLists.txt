find_package(GTest REQUIRED)
include(GoogleTest)

set(TUBESWARM_TESTS
  allocation_test
  barrier_test
  cli_test
  controller_test
  curve_test
  density_test
  determinism_test
  metrics_test
  neighbors_test
  output_test
  physics_test
  scale_test
  scenario_test
  scene_loader_test
  signal_test
  swarm_test
  tube_test
  walls_test
  width_test
)
foreach(name IN LISTS TUBESWARM_TESTS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tubeswarm_core GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TUBESWARM_EXE="$<TARGET_FILE:tubeswarm>"
    TUBESWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} tubeswarm)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
