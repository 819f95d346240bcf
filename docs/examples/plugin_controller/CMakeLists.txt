# A controller plugin for tubeswarm, built on its own:
#   cmake -S docs/examples/plugin_controller -B build/plugin_controller && cmake --build build/plugin_controller
# then run a scene with controller.type: plugin and controller.plugin: the built libsoft_saturation.so
# (scene.yaml here). It needs nothing but tubeswarm's src/engine/controller_api.hpp, found through TUBESWARM_SOURCE.
cmake_minimum_required(VERSION 3.25)
project(soft_saturation_controller LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(TUBESWARM_SOURCE "${CMAKE_CURRENT_LIST_DIR}/../../.." CACHE PATH "The tubeswarm checkout (for src/engine/controller_api.hpp)")

add_library(soft_saturation MODULE soft_saturation.cpp)
target_include_directories(soft_saturation PRIVATE ${TUBESWARM_SOURCE}/src)
target_compile_options(soft_saturation PRIVATE -Wall -Wextra -Wpedantic)
# Only the entry point need be seen from outside.
set_target_properties(soft_saturation PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX "lib")
