# The deterministic Breakout simulation (docs/RULES.md, "The game").
radiance_component(NAME sim FOLDER sim PUBLIC_HEADERS sim.h SOURCES sim.cpp levels.cpp state_io.cpp
  DEPENDS base shade PRIVATE_LIBS PkgConfig::XXHASH)
