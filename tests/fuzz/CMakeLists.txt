# libFuzzer targets (clang): configure with -DRADIANCE_FUZZ=ON -DRADIANCE_SANITIZE=ON -DCMAKE_CXX_COMPILER=clang++.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "RADIANCE_FUZZ needs clang (libFuzzer)")
endif()
# Coverage instrumentation for everything the fuzzers reach; the fuzzer's main() only for the fuzz executables.
target_compile_options(radiance_flags INTERFACE -fsanitize=fuzzer-no-link)
foreach(target fuzz_trace fuzz_script)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE radiance_replay radiance_flags PkgConfig::XXHASH)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The bug-report reader (tools/report): container, manifest, embedded trace, PNGs.
add_executable(fuzz_report fuzz_report.cpp)
target_link_libraries(fuzz_report PRIVATE radiance_report radiance_flags PkgConfig::XXHASH)
target_link_options(fuzz_report PRIVATE -fsanitize=fuzzer)
