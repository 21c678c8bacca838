find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(radiance_tests sim_test.cpp trace_test.cpp cli_test.cpp)
target_link_libraries(radiance_tests PRIVATE radiance_replay radiance_flags GTest::gtest_main)
target_compile_definitions(radiance_tests PRIVATE
  RADIANCE_TRACES_DIR="${PROJECT_SOURCE_DIR}/traces"
  RADIANCE_BINARY="$<TARGET_FILE:radiance>")
add_dependencies(radiance_tests radiance)
gtest_discover_tests(radiance_tests DISCOVERY_TIMEOUT 60)

if(RADIANCE_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(RADIANCE_FUZZ)
  add_subdirectory(fuzz)
endif()
