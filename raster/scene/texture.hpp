// Decoding an image held in memory into a Texture (texture.cpp), for the
// readers whose images are embedded or named by a file (glTF, MTL).
#pragma once

#include <string>
#include <string_view>

#include "raster/mesh_io.hpp"

namespace raster {

// A PNG or JPEG image's bytes as make_texture makes them. Throws
// InputError(source, place, "expected a PNG or JPEG image, ...") if they
// cannot be decoded or the image is past the limits of mesh_io.hpp. The
// texture's `source` is `source`, with `place` after it unless that is "image".
Texture decode_texture(std::string_view bytes, const std::string& source, const std::string& place, bool srgb,
                       TextureFilter filter, TextureWrap wrap_s, TextureWrap wrap_t);

}  // namespace raster
