find_package(benchmark REQUIRED)

add_executable(paper_narrow_bench paper_narrow_bench.cpp)
target_link_libraries(paper_narrow_bench PRIVATE tubeswarm_core benchmark::benchmark)
target_compile_definitions(paper_narrow_bench PRIVATE TUBESWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
