# The CPU reference raymarcher (oneTBB).
find_package(TBB REQUIRED)
radiance_component(NAME render_cpu FOLDER render_cpu PUBLIC_HEADERS render_cpu.h SOURCES render_cpu.cpp
  DEPENDS base shade frame PRIVATE_LIBS TBB::tbb fmt::fmt)
