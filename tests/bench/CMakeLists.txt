# Benchmarks (Google Benchmark): speed goals are met here, never in timed unit tests.
find_package(benchmark REQUIRED)

# Live path per frame (issue 9): angles -> full pose -> skinning matrices on the demo dragon.
add_executable(bench_live_pose bench_live_pose.cpp)
target_include_directories(bench_live_pose PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_live_pose PRIVATE tangible_core tangible_io benchmark::benchmark)
target_compile_definitions(bench_live_pose PRIVATE TANGIBLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
