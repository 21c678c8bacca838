# The deterministic Breakout simulation (SPEC §3).
add_library(radiance_sim STATIC sim.cpp levels.cpp state_io.cpp)
target_include_directories(radiance_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(radiance_sim PUBLIC radiance_shade radiance_flags PRIVATE PkgConfig::XXHASH)
