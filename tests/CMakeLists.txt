find_package(GTest REQUIRED)
include(GoogleTest)

# One file per source file (and per scenario); all of them in one executable, which links once.
add_executable(tubeswarm_tests
  architecture_test.cpp
  barrier_test.cpp
  box2d_timer_test.cpp
  camera_test.cpp
  cli_test.cpp
  colour_map_test.cpp
  controller_test.cpp
  curve_test.cpp
  density_test.cpp
  determinism_test.cpp
  font_test.cpp
  frame_renderer_test.cpp
  image_test.cpp
  metrics_test.cpp
  neighbors_test.cpp
  output_test.cpp
  perturbation_test.cpp
  physics_test.cpp
  recording_test.cpp
  robot_model_test.cpp
  robotarium_test.cpp
  preflight_test.cpp
  programs_test.cpp
  render_cli_test.cpp
  safety_scenario_test.cpp
  safety_test.cpp
  scale_test.cpp
  scenario_test.cpp
  scene_loader_test.cpp
  signal_test.cpp
  simulation_test.cpp
  swarm_test.cpp
  trajectory_file_test.cpp
  tube_test.cpp
  walls_test.cpp
  video_encoder_test.cpp
  width_test.cpp
  yaml_reader_test.cpp
)
# allocation_test replaces the global operator new, so it is an executable of its own.
add_executable(allocation_test allocation_test.cpp)

# box2d: for Box2dTimer, which steps a bare b2World.
target_link_libraries(tubeswarm_tests PRIVATE tubeswarm_render box2d::box2d)
# Mesa's own one-time allocations are not ours to fix (tests/lsan.supp); the executables the tests start
# inherit the setting.
set(test_environment "")
if(TUBESWARM_SANITIZE)
  set(test_environment "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")
endif()
foreach(target tubeswarm_tests allocation_test)
  target_link_libraries(${target} PRIVATE tubeswarm_core GTest::gtest_main nlohmann_json::nlohmann_json yaml-cpp)
  target_compile_definitions(${target} PRIVATE
    TUBESWARM_EXE="$<TARGET_FILE:tubeswarm>"
    TUBESWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${target} tubeswarm)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "${test_environment}")
endforeach()
