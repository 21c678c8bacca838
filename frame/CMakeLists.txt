# The frame / renderer interface between replay and the back ends: render options, frame sets and sizes, frames and
# their comparison, frame sources, the Renderer interface, and the scene packing both back ends read.
radiance_component(NAME frame FOLDER frame PUBLIC_HEADERS frame.h SOURCES frame.cpp compare.cpp
  DEPENDS base shade sim replay PRIVATE_LIBS fmt::fmt PkgConfig::XXHASH)
