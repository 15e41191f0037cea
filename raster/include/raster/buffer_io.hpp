// Encoders for the buffers beside the color image (docs/outputs.md): NumPy
// .npy arrays, OpenEXR images of float buffers, and the camera as JSON, so
// that a depth map can be back-projected with the K and pose that made it.
// Each writes a whole file's bytes to a std::ostream; writing them to a path
// (atomically, or to a device or stdout) is the caller's. Kept apart from the
// pipeline, like image_io.hpp. All functions are reentrant.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "raster/export.hpp"
#include "raster/types.hpp"

namespace raster {

class Framebuffer;

// An image-shaped buffer: `height` rows of `width` pixels of `channels`
// values each, row-major, row 0 at the top, channels interleaved (a normal
// map's pixel is x, y, z). values.size() must be width * height * channels.
template <class T>
struct BufferView {
    std::span<const T> values;
    int width = 0;
    int height = 0;
    int channels = 1;
};

// NumPy's .npy format, version 1.0 (docs/outputs.md): a C-order array of
// shape (height, width) for one channel or (height, width, channels)
// otherwise, dtype '<f4', '<u4' or '<u2' (little-endian float32, uint32,
// uint16), readable by numpy.load. Throws raster::Error if the view's
// sizes disagree or are not positive, or the stream fails.
RASTER_API void encode_npy(std::ostream& out, BufferView<float> buffer);
RASTER_API void encode_npy(std::ostream& out, BufferView<std::uint32_t> buffer);
RASTER_API void encode_npy(std::ostream& out, BufferView<std::uint16_t> buffer);

// A 16-bit grayscale PNG of a one-channel buffer (docs/outputs.md): the
// values as they are, rows Up-filtered, deflated by libdeflate (level 6).
// Throws raster::Error as encode_npy does, or for more than one channel.
RASTER_API void encode_png16(std::ostream& out, BufferView<std::uint16_t> buffer);

// OpenEXR 2 (single part, scan lines, ZIP compression of 16 lines a block,
// 32-bit float channels, lossless), written by tinyexr. `channel_names`
// names the buffer's channels in their order in the pixel (e.g. {"Z"} for
// depth, {"X", "Y", "Z"} for normals); the file lists them sorted by name,
// as OpenEXR requires. Infinities and NaNs are stored as they are. Throws
// raster::Error as encode_npy does, or if the names are not one per channel,
// empty, longer than 255 bytes or repeated.
RASTER_API void encode_exr(std::ostream& out, BufferView<float> buffer,
                           std::initializer_list<std::string_view> channel_names);

// The camera of a width x height frame as a JSON object (docs/outputs.md):
// its K (and fx, fy, cx, cy, skew), world_to_camera and camera_to_world
// (4x4, rows first, OpenCV's convention: x right, y down, z forward), near,
// far, the image size and the conventions of the depth output (camera Z,
// +inf where nothing was drawn) and of pixel coordinates, enough to
// back-project a depth map. For any camera, look-at ones included.
RASTER_API std::string camera_json(const Camera& camera, int width, int height);

// Camera Z (docs/outputs.md, "Depth") of every pixel of a frame drawn with
// FrameSetup::keep_depth and `camera` (row 0 at the top, as the color
// image): from the z-buffer's window depth d and the camera's projection,
// Z = P[3][2] / (2 d - 1 + P[2][2]) in double. So it is as precise as the
// z-buffer: the error of d (float, interpolated over each triangle)
// magnified by dZ/dd = Z^2 (far - near) / (far near); docs/outputs.md gives
// a measured case. +inf where the z-buffer holds its clear value 1 (nothing
// drawn; a surface exactly on the far plane reads as background too).
// Throws raster::Error for an empty framebuffer.
RASTER_API std::vector<float> camera_depth(const Framebuffer& framebuffer, const Camera& camera);
// The same for a one-channel buffer of window depths (FrameOutputs::depth,
// the pixel centers' at any sample count). Throws raster::Error for an empty
// view or one whose sizes disagree.
RASTER_API std::vector<float> camera_depth(BufferView<float> window_depth, const Camera& camera);

// The formats write_depth writes, by a file name's extension
// (case-insensitive): .npy (float32), .exr (one float channel "Z") or .png
// (16 bits, depth_to_png16).
enum class DepthFile : std::uint8_t { npy, exr, png };
RASTER_API std::optional<DepthFile> depth_file_kind(const std::filesystem::path& file);

// Depth as a 16-bit PNG stores it, as depth cameras do: round(Z * scale)
// (scale 1000: millimeters of a world in meters, 65.535 m at most), 0 where
// Z is +inf or rounds outside 1 to 65535. Throws raster::Error for a scale
// that is not finite and > 0.
RASTER_API std::vector<std::uint16_t> depth_to_png16(std::span<const float> depth, float scale);

// Writes a one-channel depth buffer to `file` in the format its extension
// names (a PNG with depth_to_png16(png_scale)), and camera_json to a file,
// both as write_png writes (image_io.hpp): whole or not at all, never
// destroying what is at the path. Throw raster::Error "FILE: cannot write
// depth: REASON" (or "camera JSON") for an extension depth_file_kind does
// not know, a buffer that is not one channel, or a failed write.
RASTER_API void write_depth(const std::filesystem::path& file, BufferView<float> depth, float png_scale = 1000.0f);
RASTER_API void write_camera_json(const std::filesystem::path& file, const Camera& camera, int width, int height);

// A normal map (FrameOutputs::normal, three channels) as .npy (float32,
// shape (height, width, 3)) or .exr (channels X, Y, Z) by the extension,
// written as write_depth writes; throws raster::Error "FILE: cannot write
// normals: REASON" for another extension, a buffer not of three channels
// or a failed write.
RASTER_API void write_normals(const std::filesystem::path& file, BufferView<float> normals);

// The formats write_ids writes, by a file name's extension (case-insensitive).
enum class IdFile : std::uint8_t { npy, png };
RASTER_API std::optional<IdFile> id_file_kind(const std::filesystem::path& file);

// An id buffer (FrameOutputs::object_id or triangle_id, one channel) as
// .npy (uint32) or a 16-bit grayscale .png of each value plus `png_offset`
// (modulo 2^32: 1 for triangle ids, whose no_triangle then reads 0 and
// triangle t reads t + 1), written as write_depth writes. Throws
// raster::Error "FILE: cannot write ids: REASON" for another extension, a
// buffer not of one channel, a value that a 16-bit PNG cannot hold (naming
// the first such pixel), or a failed write; nothing is written then.
RASTER_API void write_ids(const std::filesystem::path& file, BufferView<std::uint32_t> ids,
                          std::uint32_t png_offset = 0);

}  // namespace raster
