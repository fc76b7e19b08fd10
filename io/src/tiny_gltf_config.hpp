#pragma once
// tinygltf (the header of Debian's libtinygltf-dev) compiled into libbasin_io with our own settings: no image
// decoding (images keep their encoded bytes, for the output), JSON through nlohmann-json, and the namespace
// renamed so that a pipeline linking its own tinygltf beside basin gets no clash of symbols. External image
// files are read by gltf.cpp, not by tinygltf: tinygltf would look for them in the working directory too,
// read a '+' in a URI as a space, and only warn in words that name no file. Included by gltf.cpp and, with
// TINYGLTF_IMPLEMENTATION, by tiny_gltf_impl.cpp.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define tinygltf basin_tinygltf
#include <tiny_gltf.h>
