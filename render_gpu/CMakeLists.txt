# The Vulkan compute back end. Kernels are compiled from render_gpu/shaders/radiance.comp (which includes the shared
# headers under shade/) to SPIR-V by glslang at build time, with dependency tracking through glslang's depfile, so an
# edit to any shared header rebuilds them. Strict variants then pass through spirv_tool, which marks every float
# instruction NoContraction and declares RoundingModeRTE 32 (SPV_KHR_float_controls); both physics variants declare
# RoundingModeRTE too (the CPU sim confirms the GPU's physics every tick, in either mode). PhysicsFastNoRte is the fast
# physics kernel without the declaration, for fast mode on a device that lacks shaderRoundingModeRTEFloat32 (a module
# may not use a capability the device lacks). All variants are embedded in the binary as C++ arrays.
find_package(Vulkan REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

add_executable(spirv_tool spirv_tool.cpp)

set(shader_source ${CMAKE_CURRENT_SOURCE_DIR}/shaders/radiance.comp)
set(shader_dir ${CMAKE_CURRENT_BINARY_DIR}/shaders)
file(MAKE_DIRECTORY ${shader_dir})
set(kernel_headers)
set(kernels_h "// Generated: every embedded kernel. Do not edit.\n#pragma once\n")
foreach(kernel PHYSICS SHAPES RENDER BLOOM_DOWN BLOOM_BLUR_X BLOOM_BLUR_Y COMPOSITE)
  string(TOLOWER ${kernel} lower)
  # PHYSICS -> Physics, BLOOM_BLUR_X -> BloomBlurX
  string(REPLACE "_" ";" words ${lower})
  set(camel "")
  foreach(w ${words})
    string(SUBSTRING ${w} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${w} 1 -1 rest)
    string(APPEND camel "${first}${rest}")
  endforeach()
  set(modes Strict Fast)
  if(kernel STREQUAL "PHYSICS")
    list(APPEND modes FastNoRte)
  endif()
  foreach(mode ${modes})
    if(mode STREQUAL "Strict")
      set(strict 1)
      set(pass --no-contraction --rte)
    elseif(mode STREQUAL "Fast" AND kernel STREQUAL "PHYSICS")
      set(strict 0)
      set(pass --rte)
    else()
      set(strict 0)
      set(pass)
    endif()
    set(raw ${shader_dir}/${lower}_${mode}.raw.spv)
    set(header ${shader_dir}/${lower}_${mode}.h)
    add_custom_command(
      OUTPUT ${header} ${header}.spv
      COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 -DKERNEL_${kernel}=1 -DSTRICT=${strict}
              -I${CMAKE_BINARY_DIR}/include/shade --depfile ${raw}.d ${shader_source} -o ${raw} --quiet
      COMMAND spirv_tool ${pass} ${raw} ${header} kSpv${camel}${mode}
      DEPENDS ${shader_source} spirv_tool
      DEPFILE ${raw}.d
      COMMENT "SPIR-V: ${lower} (${mode})"
      VERBATIM)
    list(APPEND kernel_headers ${header})
    string(APPEND kernels_h "#include \"${lower}_${mode}.h\"\n")
  endforeach()
endforeach()
file(GENERATE OUTPUT ${shader_dir}/kernels.h CONTENT "${kernels_h}")
add_custom_target(radiance_kernels DEPENDS ${kernel_headers})
set(RADIANCE_KERNEL_SPV "${kernel_headers}" PARENT_SCOPE)

radiance_component(NAME render_gpu FOLDER render_gpu PUBLIC_HEADERS render_gpu.h vk_check.h SOURCES gpu_context.cpp gpu_renderer.cpp
  DEPENDS base shade frame PRIVATE_LIBS Vulkan::Vulkan fmt::fmt)
add_dependencies(radiance_render_gpu radiance_kernels)
target_include_directories(radiance_render_gpu PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
