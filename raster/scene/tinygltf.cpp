// tinygltf's implementation (Debian's libtinygltf-dev is one header), compiled
// once here, configured as tinygltf.hpp says.
#define TINYGLTF_IMPLEMENTATION
#include "scene/tinygltf.hpp"
