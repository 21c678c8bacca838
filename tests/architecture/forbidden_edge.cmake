# tests/architecture/forbidden_edge.cmake — run with cmake -P: declares render_cpu -> render_gpu (forbidden), or with
# -DALLOWED=1 render_cpu -> frame (allowed), through the same check radiance_component uses.
cmake_minimum_required(VERSION 3.22)
include(${COMPONENTS})
if(ALLOWED)
  radiance_check_edges(render_cpu frame base)
else()
  radiance_check_edges(render_cpu frame render_gpu)
endif()
