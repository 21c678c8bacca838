# The `radiance` command.
add_subdirectory(bench)
add_subdirectory(play)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
add_executable(radiance main.cpp cmd_record.cpp cmd_trace.cpp cmd_render.cpp cmd_validate.cpp cmd_devices.cpp
  cmd_bench.cpp cmd_accuracy.cpp render_args.cpp images.cpp)
target_link_libraries(radiance PRIVATE radiance_play radiance_bench radiance_replay radiance_render_cpu radiance_render_gpu radiance_flags CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json OpenEXR::OpenEXR PNG::PNG)
# Where `bench` finds the canonical traces when run outside the source tree.
target_compile_definitions(radiance PRIVATE RADIANCE_SOURCE_TRACES="${PROJECT_SOURCE_DIR}/traces")
