# tools/components.cmake — one folder, one component, one CMake target; the build refuses what the architecture
# forbids (docs/ARCHITECTURE.md, "Components").
#
#   radiance_component(NAME <target> FOLDER <dir> [HEADER_ONLY] PUBLIC_HEADERS <h>... [SOURCES <s>...]
#                      [DEPENDS <component>...] [LIBS <other targets>...] [PRIVATE_LIBS <other targets>...])
#
# * A component's public headers are the only files other components can include: each component exports a
#   generated include root (build/include/<name>/) holding links to its PUBLIC_HEADERS alone, at their project paths
#   ("frame/frame.h"), and nothing exports the project root. An include of another folder's internal header does not
#   compile; the folder's own internals are reached by relative includes.
# * DEPENDS names the components it may use, and only the edges listed in RADIANCE_ALLOWED_<name> below are
#   accepted: a forbidden edge stops the configure step with the edge named.
#
# The allowed edges: the picture in docs/ARCHITECTURE.md, as data. Keep the two in step.
set(RADIANCE_ALLOWED_base "")
set(RADIANCE_ALLOWED_shade "")
set(RADIANCE_ALLOWED_sim base shade)
set(RADIANCE_ALLOWED_replay base sim)
set(RADIANCE_ALLOWED_frame base shade sim replay)
set(RADIANCE_ALLOWED_render_cpu base shade frame)
set(RADIANCE_ALLOWED_render_gpu base shade frame)
set(RADIANCE_ALLOWED_bench base frame replay)
set(RADIANCE_ALLOWED_cli base replay)
set(RADIANCE_ALLOWED_play base sim replay frame render_gpu bench cli report)
set(RADIANCE_ALLOWED_report base replay frame cli)

# Checks one component's dependencies against the table; a FATAL_ERROR names the first forbidden edge.
function(radiance_check_edges name)
  if(NOT DEFINED RADIANCE_ALLOWED_${name})
    message(FATAL_ERROR "component '${name}' is not in the architecture (tools/components.cmake)")
  endif()
  foreach(dep IN LISTS ARGN)
    if(NOT dep IN_LIST RADIANCE_ALLOWED_${name})
      message(FATAL_ERROR "architecture: component '${name}' may not depend on '${dep}' "
                          "(allowed: ${RADIANCE_ALLOWED_${name}}; see docs/ARCHITECTURE.md)")
    endif()
  endforeach()
endfunction()

function(radiance_component)
  cmake_parse_arguments(C "HEADER_ONLY" "NAME;FOLDER" "PUBLIC_HEADERS;SOURCES;DEPENDS;LIBS;PRIVATE_LIBS" ${ARGN})
  radiance_check_edges(${C_NAME} ${C_DEPENDS})
  set(target radiance_${C_NAME})
  set(root ${CMAKE_BINARY_DIR}/include/${C_NAME})
  file(REMOVE_RECURSE ${root})
  foreach(h IN LISTS C_PUBLIC_HEADERS)
    get_filename_component(dir ${root}/${C_FOLDER}/${h} DIRECTORY)
    file(MAKE_DIRECTORY ${dir})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${C_FOLDER}/${h} ${root}/${C_FOLDER}/${h} SYMBOLIC)
  endforeach()
  set(deps)
  foreach(d IN LISTS C_DEPENDS)
    list(APPEND deps radiance_${d})
  endforeach()
  if(C_HEADER_ONLY)
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${root})
    target_link_libraries(${target} INTERFACE ${deps} ${C_LIBS})
  else()
    add_library(${target} STATIC ${C_SOURCES})
    target_include_directories(${target} PUBLIC ${root})
    target_link_libraries(${target} PUBLIC ${deps} ${C_LIBS} PRIVATE radiance_flags ${C_PRIVATE_LIBS})
  endif()
endfunction()
