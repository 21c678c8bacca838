# `radiance play`: the game in a window (tools/play/play.h). GLFW 3.3 and Dear ImGui 1.86 from Debian
# (libglfw3-dev, libimgui-dev: libimgui.a carries the GLFW and Vulkan backends).
find_package(Vulkan REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
radiance_component(NAME play FOLDER tools/play PUBLIC_HEADERS play.h actions.h
  SOURCES cmd_play.cpp session.cpp live.cpp watch.cpp actions.cpp hud.cpp vk_presenter.cpp swapchain.cpp
          window_presenter.cpp headless_presenter.cpp ring_presenter.cpp
          mission_control.cpp bench_window.cpp report_window.cpp
  DEPENDS base sim replay frame render_gpu bench cli report
  PRIVATE_LIBS Vulkan::Vulkan glfw PkgConfig::IMGUI nlohmann_json::nlohmann_json Threads::Threads)
