# The shading and physics code shared by the CPU (C++/GLM) and the GPU (GLSL). Header-only on the C++ side; every
# header is public (both hosts compile all of them), shade/contract.h is the contract with the hosts.
radiance_component(NAME shade FOLDER shade HEADER_ONLY
  PUBLIC_HEADERS prelude.h world.h contract.h shapes.h math.h exact.h debris.h nearest.h scene.h march.h shading.h post.h
  LIBS glm::glm)
