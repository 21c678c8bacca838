# `radiance play` end to end under Xvfb with the default Vulkan device (lavapipe in CI), validation layers on:
# keys injected with xdotool, the written trace checked, strict screenshots against the CPU reference for the window
# and the offscreen presenter, every VSync mode and the fallback, and bad input (tests/play/play_test.sh).
add_executable(play_trace_inputs trace_inputs.cpp)
target_link_libraries(play_trace_inputs PRIVATE radiance_replay radiance_flags)
add_test(NAME play.WindowHeadlessAndTraces
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/play_test.sh $<TARGET_FILE:radiance> ${CMAKE_CURRENT_BINARY_DIR}/out
          $<TARGET_FILE:play_trace_inputs>)
set_tests_properties(play.WindowHeadlessAndTraces PROPERTIES TIMEOUT 600)

# The action table walked: every key has a Mission Control control, every control a key or its reason.
add_executable(play_actions_test actions_test.cpp)
target_link_libraries(play_actions_test PRIVATE radiance_play radiance_flags)
add_test(NAME play.ActionTable COMMAND play_actions_test)

# Mission Control under Xvfb, driven by xdotool clicks at the positions from --ui-layout: panel controls into the
# trace, the config file, and a benchmark from the window against `radiance bench` (tests/play/mission_control_test.sh).
add_test(NAME play.MissionControl
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mission_control_test.sh $<TARGET_FILE:radiance> ${CMAKE_CURRENT_BINARY_DIR}/mc
          $<TARGET_FILE:play_trace_inputs> $<TARGET_FILE:play_actions_test>)
# Two benchmarks of 400 frames at 24x14 (the window's and `radiance bench`'s): about 90 s on 2 cores with lavapipe.
set_tests_properties(play.MissionControl PROPERTIES TIMEOUT 1800)
# The same with the window's benchmark at 96x54 (the quick preset's size): minutes on lavapipe, so `slow` (the gcc
# build of tools/test.sh alone).
add_test(NAME play.MissionControlBenchmarkAt96x54
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mission_control_test.sh $<TARGET_FILE:radiance> ${CMAKE_CURRENT_BINARY_DIR}/mc96
          $<TARGET_FILE:play_trace_inputs> $<TARGET_FILE:play_actions_test> 96x54)
set_tests_properties(play.MissionControlBenchmarkAt96x54 PROPERTIES TIMEOUT 1800 LABELS slow)

# In the sanitized build a window session ends with LeakSanitizer reporting 112 bytes in two allocations made inside
# Mesa's X11 presentation code, a module the Vulkan loader has unloaded by exit (so LeakSanitizer can neither name nor
# suppress it). Leak detection is off for the two window tests there; every other ASan and UBSan check stays on, and
# the GPU suite and the bug-report tests keep leak detection (render.InterruptKeepsTheFramesWritten turns it off for
# its one headless play process alone).
if(RADIANCE_SANITIZE)
  set_tests_properties(play.WindowHeadlessAndTraces play.MissionControl PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
