# The `radiance` command, and `cli`: the plumbing every subcommand shares (error reports, output folders, atomic text
# files, the Ctrl-C watch, the build description, the EXR/PNG writers), a component so that front ends built as
# components of their own (tools/play) can use it.
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
radiance_component(NAME cli FOLDER tools PUBLIC_HEADERS cli.h images.h SOURCES cli.cpp images.cpp
  DEPENDS base replay LIBS CLI11::CLI11 fmt::fmt PRIVATE_LIBS OpenEXR::OpenEXR PNG::PNG)
add_subdirectory(bench)
add_subdirectory(play)
add_subdirectory(report)
add_executable(radiance main.cpp cmd_record.cpp cmd_trace.cpp cmd_render.cpp cmd_validate.cpp cmd_devices.cpp
  cmd_bench.cpp cmd_accuracy.cpp cmd_report.cpp render_args.cpp)
target_link_libraries(radiance PRIVATE radiance_cli radiance_play radiance_report radiance_bench radiance_replay radiance_render_cpu
  radiance_render_gpu radiance_flags CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
# Where `bench` finds the canonical traces when run outside the source tree.
target_compile_definitions(radiance PRIVATE RADIANCE_SOURCE_TRACES="${PROJECT_SOURCE_DIR}/traces")
