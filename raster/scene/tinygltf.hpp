// tinygltf as Raster configures it, for every file that includes it (the
// configuration must be the same everywhere): no stb_image of its own, no
// image writing, no external images (gltf.cpp reads and decodes images).
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
