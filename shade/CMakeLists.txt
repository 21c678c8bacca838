# The shading and physics code shared by the CPU (C++/GLM) and the GPU (GLSL). Header-only on the C++ side.
add_library(radiance_shade INTERFACE)
target_include_directories(radiance_shade INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(radiance_shade INTERFACE glm::glm)
