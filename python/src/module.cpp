// The Python binding (python/README.md): raster._raster, re-exported by the
// pure-Python package raster/. It binds the public C++ API only; arrays go out
// as numpy views of the renderer's memory, and numpy meshes come in as
// raster::MeshView of the arrays' own memory (ArrayMesh).
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <raster/batch.hpp>
#include <raster/buffer_io.hpp>
#include <raster/error.hpp>
#include <raster/image_io.hpp>
#include <raster/mesh_io.hpp>
#include <raster/renderer.hpp>
#include <raster/scene.hpp>
#include <raster/view.hpp>

namespace py = pybind11;

namespace {

// A C-contiguous (rows, columns) array of T, columns one of `widths`, or a
// TypeError / ValueError naming `what`; forcecast is off, so a float64 array
// is refused rather than silently converted.
template <class T>
py::array_t<T> rows_of(const py::handle& object, const char* what, std::initializer_list<py::ssize_t> widths = {3}) {
    if (!py::isinstance<py::array>(object)) throw py::type_error(std::string(what) + ": expected a numpy array");
    const py::array array = py::reinterpret_borrow<py::array>(object);
    if (!array.dtype().is(py::dtype::of<T>()))
        throw py::type_error(std::string(what) + ": expected dtype " + std::string(py::str(py::dtype::of<T>())) +
                             ", got " + std::string(py::str(array.dtype())));
    if (array.ndim() != 2 || std::find(widths.begin(), widths.end(), array.shape(1)) == widths.end()) {
        std::string expected;
        for (const py::ssize_t w : widths)
            expected += (expected.empty() ? "(N, " : " or (N, ") + std::to_string(w) + ")";
        throw py::value_error(std::string(what) + ": expected shape " + expected + ", got " +
                              std::string(py::str(py::tuple(
                                  py::cast(std::vector<py::ssize_t>(array.shape(), array.shape() + array.ndim()))))));
    }
    if (!(array.flags() & py::array::c_style))
        throw py::value_error(std::string(what) + ": expected a C-contiguous array (numpy.ascontiguousarray)");
    return py::reinterpret_borrow<py::array_t<T>>(array);
}

// The first non-finite value of `values` (count of them), or `count`. Blocks
// are tested without branching, so the loop vectorizes; only a block that
// holds a bad value is searched for it.
std::size_t first_non_finite(const float* values, std::size_t count) {
    constexpr std::size_t block = 1024;
    for (std::size_t begin = 0; begin < count; begin += block) {
        const std::size_t last = std::min(count, begin + block);
        bool bad = false;
        for (std::size_t i = begin; i < last; ++i) bad |= !(std::fabs(values[i]) <= FLT_MAX);
        if (!bad) continue;
        for (std::size_t i = begin; i < last; ++i)
            if (!std::isfinite(values[i])) return i;
    }
    return count;
}

// A mesh viewing numpy arrays in place (python/README.md, "Meshes"): it holds
// references to them, so they live as long as it does (and the scenes'
// parts sharing it), and copies only what the arrays' layout cannot give:
// normals computed from the faces and (N, 3) colors widened to RGBA.
struct ArrayMesh {
    py::object positions, indices, normals, uvs, colors;  // the arrays viewed, None where not given
    std::vector<glm::vec3> computed_normals;              // without `normals`: from the faces
    std::vector<glm::vec4> rgba;                          // (N, 3) colors with alpha 1
    raster::MeshView view;

    // The last reference may go from C++ (a Scene's part) on any thread.
    ~ArrayMesh() {
        const py::gil_scoped_acquire gil;
        positions = indices = normals = uvs = colors = py::object();
    }
};

// `object`'s rows as V, in place: checked as rows_of does, aligned, finite
// and (unless `vertices` is SIZE_MAX) one per position. Rows narrower than V
// (colors (N, 3)) give an empty span: the caller widens them.
template <class V>
std::span<const V> vertex_rows(const py::handle& object, const char* what, std::size_t vertices,
                               std::initializer_list<py::ssize_t> widths) {
    const py::array_t<float> array = rows_of<float>(object, what, widths);
    const std::size_t rows = std::size_t(array.shape(0)), columns = std::size_t(array.shape(1));
    if (vertices != SIZE_MAX && rows != vertices)
        throw py::value_error(std::string(what) + ": expected one per position (" + std::to_string(vertices) +
                              "), got " + std::to_string(rows));
    const float* data = array.data();
    if (reinterpret_cast<std::uintptr_t>(data) % alignof(float) != 0)
        throw py::value_error(std::string(what) + ": expected memory aligned to 4 bytes (numpy.array(a) copies it)");
    const std::size_t bad = first_non_finite(data, rows * columns);
    if (bad != rows * columns)
        throw py::value_error(std::string(what) + "[" + std::to_string(bad / columns) + "]: expected finite values");
    return {reinterpret_cast<const V*>(data), columns == std::size_t(V::length()) ? rows : 0};
}

std::shared_ptr<ArrayMesh> mesh_from_arrays(const py::handle& positions, const py::handle& indices,
                                            const py::handle& normals, const py::handle& uvs,
                                            const py::handle& colors) {
    auto mesh = std::make_shared<ArrayMesh>();
    raster::MeshView& view = mesh->view;
    view.positions = vertex_rows<glm::vec3>(positions, "positions", SIZE_MAX, {3});
    mesh->positions = py::reinterpret_borrow<py::object>(positions);
    const std::size_t vertices = view.positions.size();

    const py::array_t<std::uint32_t> index_array = rows_of<std::uint32_t>(indices, "indices");
    const std::uint32_t* index_data = index_array.data();
    if (reinterpret_cast<std::uintptr_t>(index_data) % alignof(std::uint32_t) != 0)
        throw py::value_error("indices: expected memory aligned to 4 bytes (numpy.array(a) copies it)");
    view.indices = {index_data, std::size_t(index_array.shape(0)) * 3};
    // Checked once here, with the row in the message (the renderer checks
    // again at each draw, so arrays changed since cannot read out of bounds).
    std::uint32_t largest = 0;
    for (const std::uint32_t index : view.indices) largest = std::max(largest, index);
    if (largest >= vertices && !view.indices.empty()) {
        const auto bad = std::find_if(view.indices.begin(), view.indices.end(),
                                      [&](std::uint32_t index) { return index >= vertices; });
        throw py::value_error("indices[" + std::to_string((bad - view.indices.begin()) / 3) + "]: vertex " +
                              std::to_string(*bad) + " does not exist (" + std::to_string(vertices) + " positions)");
    }
    mesh->indices = py::reinterpret_borrow<py::object>(indices);

    if (normals.is_none()) {
        mesh->computed_normals = raster::vertex_normals(view);
        view.normals = mesh->computed_normals;
    } else {
        view.normals = vertex_rows<glm::vec3>(normals, "normals", vertices, {3});
    }
    if (!uvs.is_none()) view.uvs = vertex_rows<glm::vec2>(uvs, "uvs", vertices, {2});
    if (!colors.is_none()) {
        view.colors = vertex_rows<glm::vec4>(colors, "colors", vertices, {3, 4});
        if (view.colors.empty() && vertices != 0) {  // (N, 3): widened, the one copy of an input array
            const float* rgb = rows_of<float>(colors, "colors", {3}).data();
            mesh->rgba.resize(vertices);
            for (std::size_t i = 0; i < vertices; ++i)
                mesh->rgba[i] = glm::vec4(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2], 1.0f);
            view.colors = mesh->rgba;
        }
    }
    mesh->normals = py::reinterpret_borrow<py::object>(normals);
    mesh->uvs = py::reinterpret_borrow<py::object>(uvs);
    mesh->colors = py::reinterpret_borrow<py::object>(colors);
    return mesh;
}

// What a Mesh renders from, as a read-only array: the array given, or (for
// computed normals and widened colors) a view of the mesh's own copy, kept
// alive by the mesh; None where the mesh has none.
template <class V>
py::object rendered_array(const py::object& self, const py::object& given, const std::vector<V>& own,
                          py::ssize_t columns) {
    if (own.empty()) return given;
    py::array out =
        py::array_t<float>({py::ssize_t(own.size()), columns}, reinterpret_cast<const float*>(own.data()), self);
    out.attr("setflags")(py::arg("write") = false);
    return out;
}

template <int R, int C, class M>
py::array_t<float> matrix_array(const M& m) {
    py::array_t<float> out({R, C});
    auto view = out.template mutable_unchecked<2>();
    for (int r = 0; r < R; ++r)
        for (int c = 0; c < C; ++c) view(r, c) = m[c][r];  // glm is column-major
    return out;
}

glm::mat4 matrix_from_array(const py::handle& object) {
    const auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(object);
    if (!array || array.ndim() != 2 || array.shape(0) != 4 || array.shape(1) != 4)
        throw py::value_error("model: expected a 4x4 matrix");
    const auto view = array.unchecked<2>();
    glm::mat4 m;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            if (!std::isfinite(view(r, c))) throw py::value_error("model: expected finite values");
            m[c][r] = view(r, c);
        }
    return m;
}

// A renderer serves one thread at a time (docs/api.md); Python threads that
// share one get an error instead of a data race.
struct PyRenderer {
    raster::Renderer renderer;
    std::mutex busy;
};

// What one render gives back: views of the renderer's framebuffer (kept alive
// by the result) and the camera it was drawn with.
struct Frame {
    py::object renderer;  // the Python Renderer, which owns the memory the views show
    const raster::Framebuffer* framebuffer;
    const raster::FrameOutputs* outputs;  // the renderer's, empty spans for buffers not asked for
    raster::Camera camera;
    raster::FrameStats stats;
};

py::array color_view(const Frame& frame) {
    const raster::Framebuffer& fb = *frame.framebuffer;
    const py::ssize_t h = fb.height(), w = fb.width();
    return py::array_t<std::uint8_t>({h, w, py::ssize_t(4)}, {w * 4, py::ssize_t(4), py::ssize_t(1)},
                                     reinterpret_cast<const std::uint8_t*>(fb.color()), frame.renderer);
}

py::array depth_view(const Frame& frame) {
    const raster::Framebuffer& fb = *frame.framebuffer;
    const py::ssize_t h = fb.height(), w = fb.width();
    return py::array_t<float>({h, w}, {w * py::ssize_t(sizeof(float)), py::ssize_t(sizeof(float))}, fb.depth(),
                              frame.renderer);
}

// An (H, W) or (H, W, channels) view of an output buffer, or None where the
// render did not ask for it.
template <class T>
py::object output_view(const Frame& frame, std::span<const T> values, py::ssize_t channels) {
    if (values.empty()) return py::none();
    const py::ssize_t h = frame.outputs->height, w = frame.outputs->width, size = sizeof(T);
    if (channels == 1) return py::array_t<T>({h, w}, {w * size, size}, values.data(), frame.renderer);
    return py::array_t<T>({h, w, channels}, {w * channels * size, channels * size, size}, values.data(),
                          frame.renderer);
}

// Views are read-only: the renderer writes the memory, Python only reads it.
py::array read_only(py::array array) {
    array.attr("setflags")(py::arg("write") = false);
    return array;
}

}  // namespace

PYBIND11_MODULE(_raster, m) {
    m.doc() = "Raster's C++ core; use the `raster` package.";

    // raster.Error is a RuntimeError; raster.InputError (a file that cannot
    // be read) is both a raster.Error and a ValueError, and carries the file,
    // the place in it, the reason and where the file was named as attributes.
    static py::handle error = PyErr_NewException("raster.Error", PyExc_RuntimeError, nullptr);
    static py::handle input_error =
        PyErr_NewException("raster.InputError", py::make_tuple(error, py::handle(PyExc_ValueError)).ptr(), nullptr);
    m.attr("Error") = error;
    m.attr("InputError") = input_error;
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const raster::InputError& e) {
            const py::object instance = input_error(e.what());
            instance.attr("file") = e.file();
            instance.attr("place") = e.place();
            instance.attr("reason") = e.message();
            instance.attr("origin") = e.origin();
            PyErr_SetObject(input_error.ptr(), instance.ptr());
        } catch (const raster::Error& e) {
            PyErr_SetString(error.ptr(), e.what());
        }
    });

    py::class_<ArrayMesh, std::shared_ptr<ArrayMesh>>(
        m, "Mesh", "A triangle mesh viewing numpy arrays in place (no copy); python/README.md, \"Meshes\".")
        .def(py::init(&mesh_from_arrays),
             "positions (N, 3) float32, indices (M, 3) uint32, normals (N, 3) float32 or None (from the faces), "
             "uvs (N, 2) float32 or None, colors (N, 3) or (N, 4) float32 linear RGB[A] or None; "
             "C-contiguous and finite. The mesh keeps the arrays and draws from their memory: changes to "
             "them show in later renders (not while one runs); pass copies to keep it apart.",
             py::arg("positions"), py::arg("indices"), py::arg("normals") = py::none(), py::arg("uvs") = py::none(),
             py::arg("colors") = py::none())
        .def_property_readonly("vertex_count", [](const ArrayMesh& mesh) { return mesh.view.positions.size(); })
        .def_property_readonly("triangle_count", [](const ArrayMesh& mesh) { return mesh.view.triangle_count(); })
        .def_property_readonly("has_uvs", [](const ArrayMesh& mesh) { return !mesh.view.uvs.empty(); })
        .def_property_readonly("has_colors", [](const ArrayMesh& mesh) { return !mesh.view.colors.empty(); })
        .def_property_readonly("positions", [](const ArrayMesh& mesh) { return mesh.positions; })
        .def_property_readonly("indices", [](const ArrayMesh& mesh) { return mesh.indices; })
        .def_property_readonly("normals",
                               [](const py::object& self) {
                                   const ArrayMesh& mesh = self.cast<const ArrayMesh&>();
                                   return rendered_array(self, mesh.normals, mesh.computed_normals, 3);
                               })
        .def_property_readonly("uvs", [](const ArrayMesh& mesh) { return mesh.uvs; })
        .def_property_readonly("colors", [](const py::object& self) {
            const ArrayMesh& mesh = self.cast<const ArrayMesh&>();
            return rendered_array(self, mesh.colors, mesh.rgba, 4);
        });

    py::class_<raster::Scene>(m, "Scene", "A loaded scene (docs/scene-format.md).")
        .def_static(
            "parse",
            [](std::string_view json_text, const std::filesystem::path& file) {
                return raster::parse_scene(json_text, file);
            },
            "A scene from JSON text; `file` names it in errors and anchors mesh paths.", py::arg("json_text"),
            py::arg("file"))
        .def_property(
            "size", [](const raster::Scene& s) { return py::make_tuple(s.image.width, s.image.height); },
            [](raster::Scene& s, std::pair<int, int> size) {
                if (size.first < 1 || size.second < 1 || size.first > raster::max_image_side ||
                    size.second > raster::max_image_side)
                    throw py::value_error("size: expected [width, height] in 1.." +
                                          std::to_string(raster::max_image_side));
                s.image.width = size.first;
                s.image.height = size.second;
            })
        .def_property(
            "samples", [](const raster::Scene& s) { return s.samples; },
            [](raster::Scene& s, int samples) {
                if (!raster::valid_sample_count(samples))
                    throw py::value_error("samples: expected 1, 2, 4, 8 or 16, got " + std::to_string(samples));
                s.samples = samples;
            })
        .def_property_readonly("materials",
                               [](const raster::Scene& s) {
                                   py::list names;
                                   for (const auto& [name, material] : s.materials) names.append(name);
                                   return names;
                               })
        .def_property_readonly("object_count", [](const raster::Scene& s) { return s.objects.size(); })
        .def(
            "add_object",
            [](raster::Scene& s, const std::shared_ptr<ArrayMesh>& mesh, const std::string& material,
               const py::handle& model) {
                const auto found = s.materials.find(material);
                if (found == s.materials.end()) throw py::key_error("material: no material named '" + material + "'");
                // The part shares the mesh (and so its arrays), no copy.
                raster::ModelPart part{std::shared_ptr<const raster::MeshView>(mesh, &mesh->view), {}, glm::mat4(1.0f)};
                part.material = found->second;
                s.objects.push_back(
                    {{std::move(part)}, material, model.is_none() ? glm::mat4(1.0f) : matrix_from_array(model)});
            },
            "Adds `mesh` (shared, not copied) with the scene's material of that name, placed by a 4x4 model "
            "matrix (row-major).",
            py::arg("mesh"), py::arg("material"), py::arg("model") = py::none());
    m.def(
        "load_scene", [](const std::filesystem::path& path) { return raster::load_scene(path); },
        "A scene file and the meshes it names; raster.InputError names the file and place.", py::arg("path"));
    const raster::ViewOptions view_defaults;
    m.def(
        "view",
        [](const std::filesystem::path& path, std::pair<int, int> size, float azimuth, float elevation,
           const std::vector<float>& background, int samples) {
            if (background.size() != 3 && background.size() != 4)
                throw py::value_error("background: expected 3 numbers (RGB) or 4 (RGBA), got " +
                                      std::to_string(background.size()));
            if (!raster::valid_sample_count(samples))
                throw py::value_error("samples: expected 1, 2, 4, 8 or 16, got " + std::to_string(samples));
            const raster::ViewOptions options{.width = size.first,
                                              .height = size.second,
                                              .azimuth_deg = azimuth,
                                              .elevation_deg = elevation,
                                              .background = {background[0], background[1], background[2]},
                                              .background_alpha = background.size() == 4 ? background[3] : 1.0f};
            raster::Scene scene = raster::view_scene(path, options);
            scene.samples = samples;
            return scene;
        },
        "A thumbnail's scene of a model file (.gltf, .glb, .obj, .ply, .stl), as `raster view` draws it "
        "(docs/view.md): "
        "framed from `azimuth` and `elevation` degrees, lit by the view rig, `size` (width, height), "
        "`background` RGB or RGBA (alpha below 1: a cut-out), `samples` per pixel.",
        py::arg("path"), py::arg("size") = std::pair<int, int>(view_defaults.width, view_defaults.height),
        py::arg("azimuth") = view_defaults.azimuth_deg, py::arg("elevation") = view_defaults.elevation_deg,
        py::arg("background") =
            std::vector<float>{view_defaults.background.r, view_defaults.background.g, view_defaults.background.b},
        py::arg("samples") = 1);

    py::class_<Frame>(m, "Frame", "One render: read-only views of the renderer's memory, valid until its next render.")
        .def_property_readonly("color", [](const Frame& f) { return read_only(color_view(f)); })
        .def_property_readonly("depth", [](const Frame& f) { return read_only(depth_view(f)); })
        .def_property_readonly("normal",
                               [](const Frame& f) -> py::object {
                                   py::object a = output_view<float>(f, f.outputs->normal, 3);
                                   return a.is_none() ? a : read_only(a);
                               })
        .def_property_readonly("object_id",
                               [](const Frame& f) -> py::object {
                                   py::object a = output_view<std::uint32_t>(f, f.outputs->object_id, 1);
                                   return a.is_none() ? a : read_only(a);
                               })
        .def_property_readonly("triangle_id",
                               [](const Frame& f) -> py::object {
                                   py::object a = output_view<std::uint32_t>(f, f.outputs->triangle_id, 1);
                                   return a.is_none() ? a : read_only(a);
                               })
        .def(
            "camera_depth",
            [](const Frame& f) {
                const raster::Framebuffer& fb = *f.framebuffer;
                std::vector<float> z = raster::camera_depth(fb, f.camera);
                py::array_t<float> out({py::ssize_t(fb.height()), py::ssize_t(fb.width())});
                std::copy(z.begin(), z.end(), out.mutable_data());
                return out;
            },
            "Camera Z per pixel (H, W) float32, +inf on the background (docs/outputs.md): a new array.")
        .def(
            "camera_json",
            [](const Frame& f) {
                return raster::camera_json(f.camera, f.framebuffer->width(), f.framebuffer->height());
            },
            "The frame's camera as docs/outputs.md's JSON text (K, poses, near, far, size, conventions).")
        .def_property_readonly("K",
                               [](const Frame& f) {
                                   const raster::Framebuffer& fb = *f.framebuffer;
                                   return matrix_array<3, 3>(f.camera.intrinsics_for(fb.width(), fb.height()).matrix());
                               })
        .def_property_readonly("world_to_camera",
                               [](const Frame& f) { return matrix_array<4, 4>(f.camera.world_to_camera()); })
        .def_property_readonly("camera_to_world",
                               [](const Frame& f) { return matrix_array<4, 4>(f.camera.camera_to_world()); })
        .def_property_readonly("near", [](const Frame& f) { return f.camera.near_plane; })
        .def_property_readonly("far", [](const Frame& f) { return f.camera.far_plane; })
        .def_property_readonly("stats", [](const Frame& f) {
            py::dict d;
            d["triangles_in"] = f.stats.triangles_in;
            d["triangles_clipped"] = f.stats.triangles_clipped;
            d["triangles_culled"] = f.stats.triangles_culled;
            d["triangles_drawn"] = f.stats.triangles_drawn;
            d["pixels_shaded"] = f.stats.pixels_shaded;
            return d;
        });

    py::class_<PyRenderer>(m, "Renderer", "Draws scenes at a fixed size; one thread at a time.")
        .def(py::init([](int width, int height, int samples, int threads, const std::string& isa) {
                 return std::make_unique<PyRenderer>(raster::Renderer(
                     width, height, {.isa = raster::parse_isa(isa), .threads = threads, .samples = samples}));
             }),
             py::arg("width"), py::arg("height"), py::arg("samples") = 1, py::arg("threads") = 0,
             py::arg("isa") = "auto")
        .def_property_readonly("samples", [](const PyRenderer& r) { return r.renderer.samples(); })
        .def_property_readonly("width", [](const PyRenderer& r) { return r.renderer.framebuffer().width(); })
        .def_property_readonly("height", [](const PyRenderer& r) { return r.renderer.framebuffer().height(); })
        .def_property_readonly("isa", [](const PyRenderer& r) { return raster::to_string(r.renderer.isa()); })
        .def_property_readonly("threads", [](const PyRenderer& r) { return r.renderer.threads(); })
        .def(
            "render",
            [](py::object self, const raster::Scene& scene, bool normal, bool object_id, bool triangle_id) {
                PyRenderer& r = self.cast<PyRenderer&>();
                {
                    py::gil_scoped_release release;
                    const std::unique_lock lock(r.busy, std::try_to_lock);
                    if (!lock.owns_lock())
                        throw raster::Error("Renderer.render: the renderer is drawing in another thread");
                    raster::draw_scene(r.renderer, scene, true,
                                       {.normal = normal, .object_id = object_id, .triangle_id = triangle_id});
                }
                return Frame{self, &r.renderer.framebuffer(), &r.renderer.outputs(), scene.camera, r.renderer.stats()};
            },
            "Draws `scene` at the renderer's size, the GIL released; returns the Frame. `normal`, `object_id`, "
            "`triangle_id`: also compute those buffers (docs/outputs.md), else the Frame's are None.",
            py::arg("scene"), py::arg("normal") = false, py::arg("object_id") = false, py::arg("triangle_id") = false)
        .def(
            "write_png",
            [](PyRenderer& r, const std::filesystem::path& path) {
                py::gil_scoped_release release;
                const std::lock_guard lock(r.busy);
                raster::write_png(r.renderer.framebuffer(), path);
            },
            "Writes the last frame as a PNG, atomically.", py::arg("path"));

    m.def(
        "batch",
        [](const std::filesystem::path& jobs, const std::filesystem::path& out, std::optional<int> rank,
           std::optional<int> world_size, bool force, int threads, const std::string& isa, const py::object& progress) {
            raster::BatchOptions options{.jobs = jobs,
                                         .out = out,
                                         .shard = {},
                                         .force = force,
                                         .renderer = {.isa = raster::parse_isa(isa), .threads = threads}};
            if (rank) {
                options.shard = {*rank, world_size.value_or(1)};
            } else if (const auto shard = raster::shard_from_environment(world_size)) {
                options.shard = *shard;
            } else if (world_size) {
                throw py::value_error(
                    "batch: world_size without rank (and no SLURM_ARRAY_TASK_ID or "
                    "JOB_COMPLETION_INDEX in the environment)");
            }
            py::list errors;
            raster::BatchSummary summary;
            {
                py::gil_scoped_release release;
                summary =
                    raster::run_batch(options, [&](const raster::JobReport& job, const raster::BatchSummary& so_far) {
                        if (job.status != raster::JobStatus::failed && progress.is_none()) return;
                        const py::gil_scoped_acquire acquire;
                        if (job.status == raster::JobStatus::failed) errors.append(job.error);
                        if (!progress.is_none()) progress(so_far.done + so_far.skipped + so_far.failed, so_far.jobs);
                    });
            }
            py::dict result;
            result["jobs"] = summary.jobs;
            result["done"] = summary.done;
            result["skipped"] = summary.skipped;
            result["failed"] = summary.failed;
            result["seconds"] = summary.seconds;
            result["errors"] = errors;
            return result;
        },
        "Runs a JOBS file (docs/batch.md); returns the counts and the failures' messages.", py::arg("jobs"),
        py::arg("out"), py::arg("rank") = py::none(), py::arg("world_size") = py::none(), py::arg("force") = false,
        py::arg("threads") = 0, py::arg("isa") = "auto", py::arg("progress") = py::none());
    m.def("isa_available", [](const std::string& isa) { return raster::isa_available(raster::parse_isa(isa)); });
    m.def("detected_isa", [] { return raster::to_string(raster::detected_isa()); });
}
