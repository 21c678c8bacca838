# The CPU reference raymarcher (oneTBB).
find_package(TBB REQUIRED)
add_library(radiance_render_cpu STATIC render_cpu.cpp)
target_include_directories(radiance_render_cpu PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(radiance_render_cpu PUBLIC radiance_replay PRIVATE radiance_flags TBB::tbb fmt::fmt)
