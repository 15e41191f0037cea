// The extra outputs at paths (buffer_io.hpp): camera Z from the z-buffer,
// and depth maps and camera files encoded whole in memory, then put at the
// path by io::OutputFile, which never destroys what is there.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "io/output_file.hpp"
#include "raster/buffer_io.hpp"
#include "raster/error.hpp"
#include "raster/framebuffer.hpp"

namespace raster {
namespace {

void write_bytes(const std::filesystem::path& file, const char* what, const std::string& bytes) {
    io::OutputFile out(file, what);
    out.write(bytes.data(), bytes.size());  // a failed write is reported by commit()
    out.commit();
}

}  // namespace

std::vector<float> camera_depth(const Framebuffer& framebuffer, const Camera& camera) {
    if (framebuffer.width() < 1 || framebuffer.height() < 1) throw Error("camera_depth: the framebuffer is empty");
    // Window depth is z_ndc / 2 + 1/2, and z_ndc = (P22 z + P32) / -z for an
    // eye-space point at z = -Z (glm: P[column][row]).
    const glm::dmat4 p(camera.projection(framebuffer.width(), framebuffer.height()));
    const std::size_t count = std::size_t(framebuffer.width()) * std::size_t(framebuffer.height());
    std::vector<float> depth(count);
    const float* window = framebuffer.depth();
    std::transform(window, window + count, depth.begin(), [&](float d) {
        return d >= 1.0f ? std::numeric_limits<float>::infinity() : float(p[3][2] / (2.0 * double(d) - 1.0 + p[2][2]));
    });
    return depth;
}

std::optional<DepthFile> depth_file_kind(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".npy") return DepthFile::npy;
    if (ext == ".exr") return DepthFile::exr;
    if (ext == ".png") return DepthFile::png;
    return std::nullopt;
}

std::vector<std::uint16_t> depth_to_png16(std::span<const float> depth, float scale) {
    if (!(scale > 0.0f) || !std::isfinite(scale))
        throw Error("depth_to_png16: the scale is " + std::to_string(scale) + ", expected a finite number > 0");
    std::vector<std::uint16_t> out(depth.size());
    std::transform(depth.begin(), depth.end(), out.begin(), [scale](float z) {
        const double v = std::round(double(z) * double(scale));  // inf stays inf, and is refused below
        return v >= 1.0 && v <= 65535.0 ? std::uint16_t(v) : std::uint16_t(0);
    });
    return out;
}

void write_depth(const std::filesystem::path& file, BufferView<float> depth, float png_scale) {
    const auto kind = depth_file_kind(file);
    if (!kind) throw Error(file.string() + ": cannot write depth: expected a name ending in .npy, .exr or .png");
    if (depth.channels != 1)
        throw Error(file.string() + ": cannot write depth: expected one channel, got " +
                    std::to_string(depth.channels));
    std::ostringstream bytes;
    switch (*kind) {
        case DepthFile::npy: encode_npy(bytes, depth); break;
        case DepthFile::exr: encode_exr(bytes, depth, {"Z"}); break;
        case DepthFile::png: {
            const std::vector<std::uint16_t> png = depth_to_png16(depth.values, png_scale);
            encode_png16(bytes, {png, depth.width, depth.height, 1});
            break;
        }
    }
    write_bytes(file, "depth", std::move(bytes).str());
}

void write_camera_json(const std::filesystem::path& file, const Camera& camera, int width, int height) {
    write_bytes(file, "camera JSON", camera_json(camera, width, height));
}

}  // namespace raster
