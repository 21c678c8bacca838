# `radiance play`: the game in a window (tools/play/play.h). GLFW 3.3 and Dear ImGui 1.86 from Debian
# (libglfw3-dev, libimgui-dev: libimgui.a carries the GLFW and Vulkan backends).
find_package(Vulkan REQUIRED)
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
add_library(radiance_play STATIC cmd_play.cpp session.cpp live.cpp watch.cpp actions.cpp hud.cpp vk_presenter.cpp
  swapchain.cpp window_presenter.cpp headless_presenter.cpp ring_presenter.cpp)
target_include_directories(radiance_play PUBLIC ${PROJECT_SOURCE_DIR})
# The command-line plumbing (cli.h: report, currentBuild, InterruptWatch) and the PNG writer (images.h) are the
# `radiance` executable's own; this library is linked into it.
target_link_libraries(radiance_play PUBLIC radiance_render_gpu radiance_replay CLI11::CLI11 fmt::fmt
  PRIVATE radiance_flags Vulkan::Vulkan glfw PkgConfig::IMGUI)
