cmake_minimum_required(VERSION 3.25)
project(tubeswarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TUBESWARM_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(TUBESWARM_BUILD_BENCHMARKS "Build the benchmarks in tools/benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(TUBESWARM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TUBESWARM_FUZZ "Build the libFuzzer target of the scene loader (needs clang)" OFF)

if(TUBESWARM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TUBESWARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TUBESWARM_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(muparser REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# Threads for the per-robot stages; without OpenMP (clang's libomp is not installed) they run serially.
find_package(OpenMP)

# The simulation: everything but the command line.
add_library(tubeswarm_core
  src/barrier.cpp
  src/bench.cpp
  src/contacts.cpp
  src/controller.cpp
  src/curve.cpp
  src/density.cpp
  src/expression.cpp
  src/metrics.cpp
  src/neighbors.cpp
  src/output.cpp
  src/physics.cpp
  src/scene.cpp
  src/scene_loader.cpp
  src/simulation.cpp
  src/swarm.cpp
  src/tube.cpp
  src/walls.cpp
  src/width.cpp
  src/yaml_reader.cpp
)
target_include_directories(tubeswarm_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tubeswarm_core
  PUBLIC Eigen3::Eigen box2d::box2d $<$<TARGET_EXISTS:OpenMP::OpenMP_CXX>:OpenMP::OpenMP_CXX>
  PRIVATE yaml-cpp muparser::muparser nlohmann_json::nlohmann_json)
target_compile_options(tubeswarm_core PRIVATE -Wall -Wextra -Wpedantic $<$<NOT:$<TARGET_EXISTS:OpenMP::OpenMP_CXX>>:-Wno-unknown-pragmas>)

add_executable(tubeswarm src/cli/main.cpp)
target_link_libraries(tubeswarm PRIVATE tubeswarm_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(tubeswarm PRIVATE -Wall -Wextra -Wpedantic)

if(TUBESWARM_FUZZ)
  add_executable(scene_fuzzer tools/fuzz/scene_fuzzer.cpp)
  target_link_libraries(scene_fuzzer PRIVATE tubeswarm_core)
  target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
endif()

if(TUBESWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TUBESWARM_BUILD_BENCHMARKS)
  add_subdirectory(tools/benchmarks)
endif()
