// The one translation unit that holds tinygltf's implementation (see tiny_gltf_config.hpp).
#define TINYGLTF_IMPLEMENTATION
#include "tiny_gltf_config.hpp"
