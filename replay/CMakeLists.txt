# Traces: the .rtrace container, input scripts, record/verify/seek/diff (docs/TRACE_FORMAT.md).
radiance_component(NAME replay FOLDER replay PUBLIC_HEADERS replay.h chunks.h SOURCES chunks.cpp format.cpp replay.cpp script.cpp
  DEPENDS base sim PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json PkgConfig::XXHASH PkgConfig::ZSTD)
