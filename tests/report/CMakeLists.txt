# Bug reports (issue 14): the library and the container (GoogleTest; the CLI test needs the default Vulkan device,
# lavapipe in CI), and the command line end to end with the check's page in headless Chromium (report_cli_test.sh).
add_executable(radiance_report_tests report_test.cpp)
target_link_libraries(radiance_report_tests PRIVATE radiance_report radiance_render_cpu radiance_flags fmt::fmt
  PkgConfig::XXHASH GTest::gtest_main)
target_compile_definitions(radiance_report_tests PRIVATE RADIANCE_TRACES_DIR="${PROJECT_SOURCE_DIR}/traces"
  RADIANCE_BINARY="$<TARGET_FILE:radiance>")
add_dependencies(radiance_report_tests radiance)
gtest_discover_tests(radiance_report_tests TEST_PREFIX report. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_test(NAME report.CommandLineAndPageInBrowser
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_cli_test.sh $<TARGET_FILE:radiance> ${CMAKE_CURRENT_BINARY_DIR}/out
          ${PROJECT_SOURCE_DIR}/traces)
set_tests_properties(report.CommandLineAndPageInBrowser PROPERTIES TIMEOUT 300)
