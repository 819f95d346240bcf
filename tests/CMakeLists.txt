find_package(GTest REQUIRED)
include(GoogleTest)

# One file per source file (and per scenario); all of them in one executable, which links once.
add_executable(tubeswarm_tests
  barrier_test.cpp
  cli_test.cpp
  controller_test.cpp
  curve_test.cpp
  density_test.cpp
  determinism_test.cpp
  metrics_test.cpp
  neighbors_test.cpp
  output_test.cpp
  physics_test.cpp
  scale_test.cpp
  scenario_test.cpp
  scene_loader_test.cpp
  signal_test.cpp
  swarm_test.cpp
  tube_test.cpp
  walls_test.cpp
  width_test.cpp
)
# allocation_test replaces the global operator new, so it is an executable of its own.
add_executable(allocation_test allocation_test.cpp)

foreach(target tubeswarm_tests allocation_test)
  target_link_libraries(${target} PRIVATE tubeswarm_core GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE
    TUBESWARM_EXE="$<TARGET_FILE:tubeswarm>"
    TUBESWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${target} tubeswarm)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
