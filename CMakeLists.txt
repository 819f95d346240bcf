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
# Unity builds: each target's sources are compiled eight to a translation unit, so that the heavy headers
# (CLI11, nlohmann/json, Eigen, GoogleTest) are parsed and their inline code compiled once per eight files
# rather than once per file (docs/performance.md, "Set-up time"). OFF rebuilds one changed file alone.
option(TUBESWARM_UNITY_BUILD "Compile each target's sources in batches of eight" ON)
if(NOT DEFINED CMAKE_UNITY_BUILD)  # a -DCMAKE_UNITY_BUILD given on the command line wins
  set(CMAKE_UNITY_BUILD ${TUBESWARM_UNITY_BUILD})
endif()
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

# Instrumented clang builds: Eigen's small fixed-size expressions are inlined by force. In the instrumented
# build clang's inliner left them as calls, and the instrumented inflow scene took about three times as long
# (docs/performance.md, the third round). ASan instruments after inlining and UBSan's checks travel with the
# inlined bodies, so every access is still checked.
set(TUBESWARM_INSTRUMENTED_INLINE "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(TUBESWARM_INSTRUMENTED_INLINE "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
endif()
if(TUBESWARM_SANITIZE)
  # Line tables (-g1) are all a report needs; a Debug build keeps its full -g (RelWithDebInfo's is cut to -g1).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      $<$<NOT:$<CONFIG:Debug>>:-g1>)
  add_compile_definitions(${TUBESWARM_INSTRUMENTED_INLINE})
  add_link_options(-fsanitize=address,undefined)
endif()
if(TUBESWARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TUBESWARM_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -g1)  # line tables
  add_compile_definitions(${TUBESWARM_INSTRUMENTED_INLINE})
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(muparser REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# libyaml's event parser checks a scene's text (UTF-8, documents, nesting, size) before yaml-cpp builds its tree.
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
# Threads for the per-robot stages (g++'s libgomp, or clang's libomp); without OpenMP they run serially.
find_package(OpenMP)

# The simulation, layers base/ to run/ (docs/architecture.md): everything but the command line, the renderer,
# the trajectory writer and sweeps. A shared library, so that the renderer
# module (below) and the executable share one copy of it and of its globals (the stop signal).
add_library(tubeswarm_core SHARED
  # the base: geometry, grids, signals, files, processes
  src/base/file_system.cpp
  src/base/interrupt.cpp
  src/base/neighbors.cpp
  src/base/process.cpp
  # the tube: curve, widths, walls (model.md sections 2-3)
  src/tube/barrier.cpp
  src/tube/curve.cpp
  src/tube/regularity.cpp
  src/tube/tube.cpp
  src/tube/walls.cpp
  src/tube/width.cpp
  # the engine: scene, state, the step and its stages, controllers, physics
  src/engine/box2d_timer.cpp
  src/engine/consensus.cpp
  src/engine/contact_recorder.cpp
  src/engine/contacts.cpp
  src/engine/controller.cpp
  src/engine/controllers/baseline.cpp
  src/engine/controllers/controller_factory.cpp
  src/engine/controllers/decentralized.cpp
  src/engine/controllers/flow_adaptive.cpp
  src/engine/controllers/plugin.cpp
  src/engine/density.cpp
  src/engine/inflow.cpp
  src/engine/metrics.cpp
  src/engine/perturbation.cpp
  src/engine/physics.cpp
  src/engine/robot_model.cpp
  src/engine/robot_models/double_integrator.cpp
  src/engine/robot_models/single_integrator.cpp
  src/engine/robot_models/unicycle.cpp
  src/engine/robotarium.cpp
  src/engine/safety.cpp
  src/engine/safety_filter.cpp
  src/engine/scene.cpp
  src/engine/sections.cpp
  src/engine/simulation.cpp
  src/engine/swarm.cpp
  # loading: YAML scenes, expressions, overrides, preflight
  src/load/expression.cpp
  src/load/inflow_reader.cpp
  src/load/physics_limits.cpp
  src/load/placement_reader.cpp
  src/load/preflight.cpp
  src/load/scene_loader.cpp
  src/load/scene_values.cpp
  src/load/tube_reader.cpp
  src/load/work_budget.cpp
  src/load/yaml_reader.cpp
  # the run: the run loop, observers, every output file, bench
  src/run/bench.cpp
  src/run/csv_tables.cpp
  src/run/metrics_rows.cpp
  src/run/output.cpp
  src/run/run.cpp
)
target_include_directories(tubeswarm_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tubeswarm_core
  PUBLIC Eigen3::Eigen $<$<TARGET_EXISTS:OpenMP::OpenMP_CXX>:OpenMP::OpenMP_CXX>
  PRIVATE box2d::box2d yaml-cpp PkgConfig::LIBYAML muparser::muparser nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# -fno-semantic-interposition: calls within the library bind directly, as they would in a static one.
# -ftls-model=initial-exec: its thread_local scratch is reached without a __tls_get_addr call (2 % of the
# paper's run); sound because the library is always loaded with the executable, never dlopen'ed.
target_compile_options(tubeswarm_core PRIVATE -Wall -Wextra -Wpedantic -fno-semantic-interposition -ftls-model=initial-exec
                       $<$<NOT:$<TARGET_EXISTS:OpenMP::OpenMP_CXX>>:-Wno-unknown-pragmas>)

# The renderer: OSMesa frames, PNG files, ffmpeg videos. Its shaders are embedded from shaders/ at build time.
set(TUBESWARM_SHADERS
  shaders/disc.frag shaders/disc.vert shaders/field.frag shaders/field.vert
  shaders/shape.frag shaders/shape.vert shaders/text.frag shaders/text.vert)
list(TRANSFORM TUBESWARM_SHADERS PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE shader_paths)
string(REPLACE ";" "|" shader_list "${shader_paths}")  # one shell word
set(embedded_shaders ${PROJECT_BINARY_DIR}/generated/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${embedded_shaders}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded_shaders} "-DSHADERS=${shader_list}"
          -P ${PROJECT_SOURCE_DIR}/tools/embed_shaders.cmake
  DEPENDS ${shader_paths} ${PROJECT_SOURCE_DIR}/tools/embed_shaders.cmake
  COMMENT "Embedding shaders/ into the executable"
  VERBATIM)
# The renderer: a shared library that the executable loads on first use (src/render/renderer_module.hpp),
# so that commands drawing no frame never load OSMesa, LLVM or FreeType. The tests link it directly.
add_library(tubeswarm_render SHARED
  src/render/camera.cpp
  src/render/colour_map.cpp
  src/render/density_grid.cpp
  src/render/font.cpp
  src/render/frame_gpu.cpp
  src/render/frame_renderer.cpp
  src/render/hud.cpp
  src/render/gl_context.cpp
  src/render/image.cpp
  src/render/label_placement.cpp
  src/render/preview.cpp
  src/render/recording.cpp
  src/render/robot_layer.cpp
  src/render/renderer_module.cpp
  src/render/shader_program.cpp
  src/render/tube_layer.cpp
  src/render/video_encoder.cpp
  ${embedded_shaders}
)
target_link_libraries(tubeswarm_render PUBLIC tubeswarm_core PRIVATE PkgConfig::OSMESA PNG::PNG Freetype::Freetype)
target_compile_options(tubeswarm_render PRIVATE -Wall -Wextra -Wpedantic)

# The trajectory writer (trajectories.h5, Debian's libhdf5): a module loaded only by runs that ask for it, as
# the renderer is, since HDF5 links 35 libraries (curl, krb5, ...) that every start would otherwise map.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
add_library(tubeswarm_trajectories SHARED src/trajectories/trajectory_file.cpp src/trajectories/trajectory_module.cpp)
target_link_libraries(tubeswarm_trajectories PUBLIC tubeswarm_core PRIVATE PkgConfig::HDF5)
target_compile_options(tubeswarm_trajectories PRIVATE -Wall -Wextra -Wpedantic)
# The version, from project() above only: --version and trajectories.h5's tubeswarm_version attribute.
target_compile_definitions(tubeswarm_trajectories PRIVATE TUBESWARM_VERSION="${PROJECT_VERSION}")

# Sweeps: specs, plans, jobs and their executors (local, Slurm), the tables. Static: only the executable
# and the tests use it.
find_package(Boost 1.74 REQUIRED)  # Boost.Math's t and normal quantiles (headers only)
add_library(tubeswarm_sweep STATIC
  src/sweep/aggregate.cpp
  src/sweep/job.cpp
  src/sweep/local_executor.cpp
  src/sweep/slurm_executor.cpp
  src/sweep/statistics.cpp
  src/sweep/sweep_plan.cpp
  src/sweep/sweep_spec.cpp
)
target_link_libraries(tubeswarm_sweep PUBLIC tubeswarm_core PRIVATE yaml-cpp nlohmann_json::nlohmann_json Boost::headers)
target_compile_options(tubeswarm_sweep PRIVATE -Wall -Wextra -Wpedantic)

# The command line: main.cpp and one file per command, each registering itself (src/cli/command.hpp).
add_executable(tubeswarm
  src/cli/main.cpp src/cli/command.cpp src/cli/flags.cpp src/cli/recording.cpp src/cli/load_module.cpp
  src/cli/plots.cpp src/cli/sanitizer_options.cpp
  src/cli/batch.cpp src/cli/bench.cpp src/cli/compare.cpp src/cli/preview.cpp src/cli/render.cpp src/cli/run.cpp
  src/cli/sweep.cpp src/cli/validate.cpp src/cli/export_geometry.cpp)
target_link_libraries(tubeswarm PRIVATE tubeswarm_core tubeswarm_sweep CLI11::CLI11 nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
add_dependencies(tubeswarm tubeswarm_render tubeswarm_trajectories)  # not linked: loaded from beside the executable
target_compile_definitions(tubeswarm PRIVATE TUBESWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           TUBESWARM_VERSION="${PROJECT_VERSION}")
# The plotting scripts beside the executable, so they are found wherever the executable is run from; copied
# whenever a script changes (a POST_BUILD step would copy only when the executable relinks). The executable's
# folder is set here, so that the copies are beside it whatever the including project sets.
set_target_properties(tubeswarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
set(plot_scripts)
foreach(script plots.py sweep_plots.py)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/${script}
    COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/tools/${script} ${PROJECT_BINARY_DIR}/${script}
    DEPENDS ${PROJECT_SOURCE_DIR}/tools/${script})
  list(APPEND plot_scripts ${PROJECT_BINARY_DIR}/${script})
endforeach()
add_custom_target(tubeswarm_plot_scripts ALL DEPENDS ${plot_scripts})
add_dependencies(tubeswarm tubeswarm_plot_scripts)
target_compile_options(tubeswarm PRIVATE -Wall -Wextra -Wpedantic)

# The Python module (src/python/, python/tubeswarm/, docs/python.md): pybind11 and numpy from Debian, built for
# the interpreter tools/python.sh chooses (Debian's /usr/bin/python3 when it has numpy), given as
# TUBESWARM_PYTHON; left out, saying why, when there is no pybind11 or no interpreter with numpy.
option(TUBESWARM_BUILD_PYTHON "Build the Python module into build/python/tubeswarm" ON)
if(TUBESWARM_BUILD_PYTHON)
  if(NOT TUBESWARM_PYTHON)
    execute_process(COMMAND ${PROJECT_SOURCE_DIR}/tools/python.sh --which OUTPUT_VARIABLE chosen_python
                    OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE no_python)
    if(no_python EQUAL 0)
      set(TUBESWARM_PYTHON ${chosen_python} CACHE FILEPATH "The Python interpreter the module is built for")
    endif()
  endif()
  if(TUBESWARM_PYTHON)
    set(Python_EXECUTABLE ${TUBESWARM_PYTHON})
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.10 CONFIG)
  endif()
  if(NOT TUBESWARM_PYTHON OR NOT pybind11_FOUND)
    message(WARNING "tubeswarm: the Python module is left out: it needs pybind11-dev and a python3 with numpy "
                    "(tools/install-deps.sh installs both)")
  else()
    message(STATUS "tubeswarm: the Python module is built for ${TUBESWARM_PYTHON}")
    set(python_package ${PROJECT_BINARY_DIR}/python/tubeswarm)
    # cli/load_module.cpp: the executable's loader of the renderer and the trajectory writer, shared.
    pybind11_add_module(_tubeswarm NO_EXTRAS src/python/module.cpp src/python/python_controller.cpp src/python/simulation.cpp
                        src/cli/load_module.cpp)
    target_link_libraries(_tubeswarm PRIVATE tubeswarm_core ${CMAKE_DL_LIBS})
    target_compile_definitions(_tubeswarm PRIVATE TUBESWARM_VERSION="${PROJECT_VERSION}")
    target_compile_options(_tubeswarm PRIVATE -Wall -Wextra)
    set_target_properties(_tubeswarm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${python_package})
    add_dependencies(_tubeswarm tubeswarm tubeswarm_trajectories tubeswarm_render)  # beside the core: sweeps run the executable
    # The package's Python files beside the module, copied whenever one changes.
    file(GLOB python_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/tubeswarm/*.py)
    set(python_copies)
    foreach(source ${python_sources})
      get_filename_component(name ${source} NAME)
      add_custom_command(OUTPUT ${python_package}/${name}
        COMMAND ${CMAKE_COMMAND} -E copy ${source} ${python_package}/${name} DEPENDS ${source})
      list(APPEND python_copies ${python_package}/${name})
    endforeach()
    add_custom_target(tubeswarm_python_package ALL DEPENDS ${python_copies})
    add_dependencies(_tubeswarm tubeswarm_python_package)
  endif()
endif()

if(TUBESWARM_FUZZ)
  add_executable(scene_fuzzer tools/fuzz/scene_fuzzer.cpp)
  target_link_libraries(scene_fuzzer PRIVATE tubeswarm_core)
  target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
  add_executable(sweep_spec_fuzzer tools/fuzz/sweep_spec_fuzzer.cpp)
  target_link_libraries(sweep_spec_fuzzer PRIVATE tubeswarm_sweep)
  target_link_options(sweep_spec_fuzzer PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(sweep_spec_fuzzer PRIVATE TUBESWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TUBESWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TUBESWARM_BUILD_BENCHMARKS)
  add_subdirectory(tools/benchmarks)
endif()
