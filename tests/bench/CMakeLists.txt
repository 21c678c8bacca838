# Micro-benchmarks (Google Benchmark). They print figures; nothing here asserts a time.
find_package(benchmark REQUIRED)
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE radiance_replay radiance_flags benchmark::benchmark)
target_compile_definitions(sim_bench PRIVATE RADIANCE_TRACES_DIR="${PROJECT_SOURCE_DIR}/traces")
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE radiance_render_cpu radiance_flags benchmark::benchmark)
target_compile_definitions(render_bench PRIVATE RADIANCE_TRACES_DIR="${PROJECT_SOURCE_DIR}/traces")
