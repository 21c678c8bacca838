# `radiance play` end to end under Xvfb with the default Vulkan device (lavapipe in CI), validation layers on:
# keys injected with xdotool, the written trace checked, strict screenshots against the CPU reference for the window
# and the offscreen presenter, every VSync mode and the fallback, and bad input (tests/play/play_test.sh).
add_executable(play_trace_inputs trace_inputs.cpp)
target_link_libraries(play_trace_inputs PRIVATE radiance_replay radiance_flags)
add_test(NAME play.WindowHeadlessAndTraces
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/play_test.sh $<TARGET_FILE:radiance> ${CMAKE_CURRENT_BINARY_DIR}/out
          $<TARGET_FILE:play_trace_inputs>)
set_tests_properties(play.WindowHeadlessAndTraces PROPERTIES TIMEOUT 600)
