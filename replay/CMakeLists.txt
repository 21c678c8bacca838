# Traces: the .rtrace container, input scripts, record/verify/seek/diff (SPEC §4).
add_library(radiance_replay STATIC format.cpp replay.cpp script.cpp renderer.cpp compare.cpp)
target_include_directories(radiance_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(radiance_replay PUBLIC radiance_sim PRIVATE radiance_flags fmt::fmt nlohmann_json::nlohmann_json
  PkgConfig::XXHASH PkgConfig::ZSTD)
