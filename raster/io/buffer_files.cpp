// The extra outputs at paths (buffer_io.hpp): camera Z from the z-buffer,
// and depth maps and camera files encoded straight into an io::OutputFile,
// which never destroys what is there. Not encoded into memory first: a
// 1080p normal map is 25 MB, and a string stream grown to it copied and
// page-faulted about twice that (docs/outputs.md).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <ostream>
#include <streambuf>
#include <string>

#include "io/output_file.hpp"
#include "raster/buffer_io.hpp"
#include "raster/error.hpp"
#include "raster/framebuffer.hpp"

namespace raster {
namespace {

std::string lower_extension(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

void write_bytes(const std::filesystem::path& file, const char* what, const std::string& bytes) {
    io::OutputFile out(file, what);
    out.write(bytes.data(), bytes.size());  // a failed write is reported by commit()
    out.commit();
}

// An output stream into an OutputFile. It never fails the stream: the
// file's first failed write is what commit() reports, with the path and
// the system's reason.
class OutputFileBuffer : public std::streambuf {
public:
    explicit OutputFileBuffer(io::OutputFile& out) : out_(out) {}

protected:
    std::streamsize xsputn(const char* bytes, std::streamsize count) override {
        out_.write(bytes, std::size_t(count));
        return count;
    }
    int_type overflow(int_type c) override {
        if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
        const char byte = traits_type::to_char_type(c);
        out_.write(&byte, 1);
        return c;
    }

private:
    io::OutputFile& out_;
};

// Encodes into the file at `file` with encode(std::ostream&), then commits.
template <class Encode>
void write_encoded(const std::filesystem::path& file, const char* what, Encode&& encode) {
    io::OutputFile out(file, what);
    OutputFileBuffer buffer(out);
    std::ostream stream(&buffer);
    encode(stream);
    out.commit();
}

}  // namespace

std::vector<float> camera_depth(const Framebuffer& framebuffer, const Camera& camera) {
    if (framebuffer.width() < 1 || framebuffer.height() < 1) throw Error("camera_depth: the framebuffer is empty");
    const std::size_t count = std::size_t(framebuffer.width()) * std::size_t(framebuffer.height());
    return camera_depth({{framebuffer.depth(), count}, framebuffer.width(), framebuffer.height(), 1}, camera);
}

std::vector<float> camera_depth(BufferView<float> window_depth, const Camera& camera) {
    const int width = window_depth.width, height = window_depth.height;
    if (width < 1 || height < 1 || window_depth.channels != 1 ||
        window_depth.values.size() != std::size_t(width) * std::size_t(height))
        throw Error("camera_depth: expected a non-empty one-channel buffer of width x height depths, got " +
                    std::to_string(window_depth.values.size()) + " values for " + std::to_string(width) + " x " +
                    std::to_string(height) + " x " + std::to_string(window_depth.channels));
    // Window depth is z_ndc / 2 + 1/2, and z_ndc = (P22 z + P32) / -z for an
    // eye-space point at z = -Z (glm: P[column][row]).
    const glm::dmat4 p(camera.projection(width, height));
    std::vector<float> depth(window_depth.values.size());
    std::transform(window_depth.values.begin(), window_depth.values.end(), depth.begin(), [&](float d) {
        return d >= 1.0f ? std::numeric_limits<float>::infinity() : float(p[3][2] / (2.0 * double(d) - 1.0 + p[2][2]));
    });
    return depth;
}

std::optional<DepthFile> depth_file_kind(const std::filesystem::path& file) {
    const std::string ext = lower_extension(file);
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
    // Refused before the file is opened: a bad scale writes nothing.
    const std::vector<std::uint16_t> png =
        *kind == DepthFile::png ? depth_to_png16(depth.values, png_scale) : std::vector<std::uint16_t>();
    write_encoded(file, "depth", [&](std::ostream& bytes) {
        switch (*kind) {
            case DepthFile::npy: encode_npy(bytes, depth); break;
            case DepthFile::exr: encode_exr(bytes, depth, {"Z"}); break;
            case DepthFile::png: encode_png16(bytes, {png, depth.width, depth.height, 1}); break;
        }
    });
}

void write_camera_json(const std::filesystem::path& file, const Camera& camera, int width, int height) {
    write_bytes(file, "camera JSON", camera_json(camera, width, height));
}

void write_normals(const std::filesystem::path& file, BufferView<float> normals) {
    const std::string ext = lower_extension(file);
    if (ext != ".npy" && ext != ".exr")
        throw Error(file.string() + ": cannot write normals: expected a name ending in .npy or .exr");
    if (normals.channels != 3)
        throw Error(file.string() + ": cannot write normals: expected three channels, got " +
                    std::to_string(normals.channels));
    write_encoded(file, "normals", [&](std::ostream& bytes) {
        if (ext == ".npy") encode_npy(bytes, normals);
        else encode_exr(bytes, normals, {"X", "Y", "Z"});
    });
}

std::optional<IdFile> id_file_kind(const std::filesystem::path& file) {
    const std::string ext = lower_extension(file);
    if (ext == ".npy") return IdFile::npy;
    if (ext == ".png") return IdFile::png;
    return std::nullopt;
}

void write_ids(const std::filesystem::path& file, BufferView<std::uint32_t> ids, std::uint32_t png_offset) {
    const auto kind = id_file_kind(file);
    if (!kind) throw Error(file.string() + ": cannot write ids: expected a name ending in .npy or .png");
    if (ids.channels != 1)
        throw Error(file.string() + ": cannot write ids: expected one channel, got " + std::to_string(ids.channels));
    if (*kind == IdFile::npy) {
        write_encoded(file, "ids", [&](std::ostream& bytes) { encode_npy(bytes, ids); });
        return;
    }
    // Refused before the file is opened: an id a 16-bit PNG cannot hold writes nothing.
    std::vector<std::uint16_t> png(ids.values.size());
    for (std::size_t i = 0; i < png.size(); ++i) {
        const std::uint32_t v = ids.values[i] + png_offset;
        if (v > 0xffffu) {
            const std::size_t width = std::size_t(std::max(ids.width, 1));
            throw Error(file.string() + ": cannot write ids: pixel (" + std::to_string(i % width) + ", " +
                        std::to_string(i / width) + ") holds " + std::to_string(ids.values[i]) +
                        ", more than a 16-bit PNG holds (" + std::to_string(0xffffu - png_offset) +
                        " at most here); write a .npy instead");
        }
        png[i] = std::uint16_t(v);
    }
    write_encoded(file, "ids", [&](std::ostream& bytes) { encode_png16(bytes, {png, ids.width, ids.height, 1}); });
}

}  // namespace raster
