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

# One GLSL compute shader to an embedded C++ array: glslang compiles SOURCE (with DEFINES) to a .raw.spv beside HEADER,
# spirv_tool applies PASSES (--no-contraction, --rte) and writes HEADER with the words as SYMBOL (and HEADER.spv, the
# module as embedded). Two commands, because a depfile must name its command's first output: glslang's lists the
# headers the .raw.spv was compiled from (one command with HEADER first never matched it, so every build redid every
# kernel and relinked everything). Also used by tests/.
function(radiance_spirv)
  cmake_parse_arguments(ARG "" "SOURCE;HEADER;SYMBOL;LABEL" "DEFINES;PASSES" ${ARGN})
  string(REGEX REPLACE "\\.h$" ".raw.spv" raw ${ARG_HEADER})
  add_custom_command(
    OUTPUT ${raw}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 ${ARG_DEFINES} -I${CMAKE_BINARY_DIR}/include/shade
            --depfile ${raw}.d ${ARG_SOURCE} -o ${raw} --quiet
    DEPENDS ${ARG_SOURCE}
    DEPFILE ${raw}.d
    COMMENT "SPIR-V: ${ARG_LABEL}"
    VERBATIM)
  add_custom_command(
    OUTPUT ${ARG_HEADER} ${ARG_HEADER}.spv
    COMMAND spirv_tool ${ARG_PASSES} ${raw} ${ARG_HEADER} ${ARG_SYMBOL}
    DEPENDS ${raw} spirv_tool
    COMMENT "SPIR-V: ${ARG_LABEL}, marked and embedded"
    VERBATIM)
endfunction()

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
    set(header ${shader_dir}/${lower}_${mode}.h)
    radiance_spirv(SOURCE ${shader_source} HEADER ${header} SYMBOL kSpv${camel}${mode} LABEL "${lower} (${mode})"
                   DEFINES -DKERNEL_${kernel}=1 -DSTRICT=${strict} PASSES ${pass})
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
