# The `radiance` command.
add_executable(radiance main.cpp cmd_record.cpp cmd_trace.cpp)
target_link_libraries(radiance PRIVATE radiance_replay radiance_flags CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
