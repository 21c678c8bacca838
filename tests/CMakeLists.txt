find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(radiance_tests sim_test.cpp trace_test.cpp cli_test.cpp render_test.cpp exact_test.cpp scene_exact_test.cpp
  bench_test.cpp reference_test.cpp accuracy_test.cpp)
target_link_libraries(radiance_tests PRIVATE radiance_bench radiance_replay radiance_render_cpu radiance_flags fmt::fmt
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(radiance_tests PRIVATE
  RADIANCE_TRACES_DIR="${PROJECT_SOURCE_DIR}/traces"
  RADIANCE_SANITIZED=$<BOOL:${RADIANCE_SANITIZE}>
  RADIANCE_BINARY="$<TARGET_FILE:radiance>")
add_dependencies(radiance_tests radiance)
gtest_discover_tests(radiance_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# The Vulkan back end needs a device (lavapipe in CI); one process for the suite so that the device is set up once.
add_executable(radiance_gpu_tests gpu_test.cpp)
find_package(Vulkan REQUIRED)
target_link_libraries(radiance_gpu_tests PRIVATE radiance_render_gpu radiance_render_cpu radiance_flags fmt::fmt Vulkan::Vulkan
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(radiance_gpu_tests PRIVATE RADIANCE_TRACES_DIR="${PROJECT_SOURCE_DIR}/traces"
  RADIANCE_SANITIZED=$<BOOL:${RADIANCE_SANITIZE}>
  RADIANCE_BINARY="$<TARGET_FILE:radiance>")
# The kernel that runs shade/exact.h alone (compiled, marked NoContraction and declared RoundingModeRTE like the strict
# kernels).
radiance_spirv(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/glsl/exact_check.comp HEADER ${CMAKE_CURRENT_BINARY_DIR}/exact_check_spv.h
               SYMBOL kSpvExactCheck LABEL "exact_check (strict)" PASSES --no-contraction --rte)
target_sources(radiance_gpu_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/exact_check_spv.h)
target_include_directories(radiance_gpu_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME gpu.Suite COMMAND radiance_gpu_tests)
set_tests_properties(gpu.Suite PROPERTIES TIMEOUT 1200)

# The benchmark end to end on the default device, and its report in headless Chromium (screenshots in bench_report/; tests/report/ is the bug-report suite).
add_test(NAME bench.QuickRunAndReportInBrowser
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:radiance> ${CMAKE_CURRENT_BINARY_DIR}/bench_report)
set_tests_properties(bench.QuickRunAndReportInBrowser PROPERTIES TIMEOUT 900)
# Ctrl-C, SIGTERM and SIGHUP during a render: the frames written so far, listed in render.json as incomplete, exit 1;
# SIGHUP ignored under nohup; SIGTERM ending a headless play session with its trace written.
add_test(NAME render.InterruptKeepsTheFramesWritten
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_interrupt_test.sh $<TARGET_FILE:radiance> ${PROJECT_SOURCE_DIR}/traces
          ${CMAKE_CURRENT_BINARY_DIR}/render_interrupt)
set_tests_properties(render.InterruptKeepsTheFramesWritten PROPERTIES TIMEOUT 300)
# The accuracy sweep end to end on the default device (bad timing options, a small sweep), its page and the made-up
# sweep's page (tests/accuracy_fixture.h: known frontier and order, 854x480 pictures) in headless Chromium.
add_executable(accuracy_page_fixture accuracy_page_fixture.cpp)
target_link_libraries(accuracy_page_fixture PRIVATE radiance_bench radiance_cli radiance_replay radiance_flags fmt::fmt)
add_test(NAME accuracy.SweepAndPageInBrowser
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_page_test.sh $<TARGET_FILE:radiance> $<TARGET_FILE:accuracy_page_fixture>
          ${PROJECT_SOURCE_DIR}/traces ${CMAKE_CURRENT_BINARY_DIR}/accuracy_page)
set_tests_properties(accuracy.SweepAndPageInBrowser PROPERTIES TIMEOUT 600)
# The deterministic benchmark (strict frames against traces/reference/): the default device and the CPU against the
# shipped 24x14 list, lists for other settings not applied, a corrupted list failing at its tick; and the quick preset
# itself on the default device against the shipped quick list (slow: about three minutes on lavapipe).
add_test(NAME bench.StrictFramesAgainstReferenceLists
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/strict_bench_test.sh $<TARGET_FILE:radiance> ${PROJECT_SOURCE_DIR}/traces
          ${CMAKE_CURRENT_BINARY_DIR}/strict_bench)
set_tests_properties(bench.StrictFramesAgainstReferenceLists PROPERTIES TIMEOUT 600)
add_test(NAME bench.StrictQuickPresetAgainstShippedList
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/strict_bench_test.sh $<TARGET_FILE:radiance> ${PROJECT_SOURCE_DIR}/traces
          ${CMAKE_CURRENT_BINARY_DIR}/strict_quick quick)
set_tests_properties(bench.StrictQuickPresetAgainstShippedList PROPERTIES TIMEOUT 900 LABELS slow)

# traces/regenerate.sh gives back every shipped trace (golden.txt's hashes; the same inputs and states).
add_test(NAME traces.RegenerateReproducesTheShippedTraces
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/regenerate_test.sh $<TARGET_FILE:radiance> ${PROJECT_SOURCE_DIR}/traces
          ${CMAKE_CURRENT_BINARY_DIR}/regenerate)
set_tests_properties(traces.RegenerateReproducesTheShippedTraces PROPERTIES TIMEOUT 300)  # about 5 s

# The shared shading headers must stay valid GLSL (compiled through a tiny compute shader that includes them all)
# and keep to the common subset's rules (no swizzles).
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
add_test(NAME glsl.SharedHeadersCompile
  COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 -I${CMAKE_BINARY_DIR}/include/shade
          ${CMAKE_CURRENT_SOURCE_DIR}/glsl/shade_check.comp -o ${CMAKE_CURRENT_BINARY_DIR}/shade_check.spv)
add_test(NAME glsl.SharedHeadersHaveNoSwizzles
  COMMAND sh -c "! grep -nE '[.](xyz|xy|yz|xz|zw|xyzw|rgb|rgba|rg)[^a-zA-Z0-9_]' ${PROJECT_SOURCE_DIR}/shade/*.h")

add_subdirectory(play)
add_subdirectory(report)

if(RADIANCE_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(RADIANCE_FUZZ)
  add_subdirectory(fuzz)
endif()

# The architecture the build enforces: probes compiled with each component's own include paths.
set(arch_args)
foreach(c render_cpu render_gpu sim frame bench)
  list(APPEND arch_args "${c}=$<JOIN:$<TARGET_PROPERTY:radiance_${c},INCLUDE_DIRECTORIES>,:>")
endforeach()
add_test(NAME architecture.BuildRefusesForbiddenIncludesAndEdges
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check.sh ${CMAKE_CXX_COMPILER} ${arch_args})
