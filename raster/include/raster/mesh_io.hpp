// Mesh sources: Wavefront OBJ, PLY and STL files and the scene format's procedural
// primitives, built exactly as docs/scene-format.md specifies so that two
// renderers of one scene draw the same triangles. Every function here is
// reentrant: it touches nothing but its arguments, so any number of threads
// may load meshes at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "raster/error.hpp"
#include "raster/export.hpp"
#include "raster/types.hpp"

namespace raster {

// Limits of the OBJ reader, so that a hostile file is refused before it costs
// more memory than a few times its size: a file of at most 1 GiB, and at most
// 2^24 (16,777,216) records of each kind (v, vn, vt) and triangles after
// triangulation. A mesh at the limits takes about 1 GiB (the bunny has 1,839
// vertices and 3,674 triangles).
inline constexpr std::uintmax_t max_obj_file_bytes = std::uintmax_t(1) << 30;
inline constexpr std::size_t max_obj_records = std::size_t(1) << 24;
inline constexpr std::size_t max_obj_triangles = std::size_t(1) << 24;

// Limits of one load_scene / load_obj / parse_* call, for input from
// untrusted sources (a server's uploads): lower them per call. The defaults
// are the limits above and in scene.hpp.
struct LoadOptions {
    // Bytes of each file read; 0: the reader's own limit (max_obj_file_bytes
    // for an OBJ file, max_scene_file_bytes for a scene file). A scene's
    // limit applies to its OBJ files too.
    std::uintmax_t max_file_bytes = 0;
    // Triangles of an OBJ file after triangulation, and of a scene's objects
    // in all (max_obj_triangles = max_scene_triangles).
    std::size_t max_triangles = max_obj_triangles;
    // `v`, `vn` and `vt` records of an OBJ file, each kind.
    std::size_t max_vertices = max_obj_records;
};

// Reads a Wavefront OBJ file: `v`, `vn` and `f` records (other records, such
// as `vt`, `o`, `g`, `usemtl`, are skipped; `#` starts a comment). Polygons
// are triangulated as fans from their first vertex; negative (relative)
// indices are resolved. When every face gives normals, the output has one
// vertex per distinct (position, normal) pair; otherwise (no normals, or only
// some faces have them) it keeps one vertex per `v` record and gets smooth
// area-weighted normals (compute_vertex_normals), ignoring the file's.
// Coordinates are taken as they are (no unit or axis conversion).
// Throws InputError(FILE, "line N", ...) for a malformed record, an index
// out of range or a limit of `options` passed, InputError(FILE, "open", ...)
// if the file cannot be read or is larger than its limit.
RASTER_API Mesh load_obj(const std::filesystem::path& file, const LoadOptions& options = {});
// The same, from the file's bytes (a std::string or any buffer as a
// string_view; not copied); `file_name` is used only in messages.
// options.max_file_bytes is not applied: the caller holds the bytes already.
RASTER_API Mesh parse_obj(std::string_view text, const std::string& file_name, const LoadOptions& options = {});

// Reads a PLY file, ASCII or binary of either byte order: the vertex
// element's x y z, and if present nx ny nz, red green blue [alpha] (integer
// channels scaled by their type's maximum, float ones taken as in [0, 1];
// both sRGB-encoded, as PLY tools show them, and decoded to linear
// Mesh::colors; alpha kept as it is) and u v (or s t, texture_u texture_v);
// the face element's vertex_indices (or vertex_index) lists, fanned into
// triangles. Other elements and properties are read past. Without normals
// the mesh gets smooth area-weighted ones (compute_vertex_normals).
// Throws InputError(FILE, "line N" or "byte N", ...) for a malformed header
// or body, an index out of range or a limit of `options` passed (vertices:
// max_vertices, triangles: max_triangles); InputError(FILE, "open", ...) if
// the file cannot be read or is larger than its limit (max_obj_file_bytes
// unless options.max_file_bytes).
RASTER_API Mesh load_ply(const std::filesystem::path& file, const LoadOptions& options = {});
RASTER_API Mesh parse_ply(std::string_view bytes, const std::string& file_name, const LoadOptions& options = {});

// Reads an STL file, ASCII or binary (told apart by the binary size rule,
// 84 + 50 n bytes): each facet's three corners, unshared, with the facet's
// normal (the corners' counter-clockwise cross product where the file's is
// zero or missing), so the model is faceted. Throws InputError(FILE, "line
// N", ...) (ASCII) or InputError(FILE, "facet N (byte M)", ...) (binary),
// and InputError(FILE, "open", ...) as load_ply.
RASTER_API Mesh load_stl(const std::filesystem::path& file, const LoadOptions& options = {});
RASTER_API Mesh parse_stl(std::string_view bytes, const std::string& file_name, const LoadOptions& options = {});

// The reader of a mesh file, by its extension: .ply, .stl, .gltf and .glb
// (any case) are PLY, STL and glTF 2.0, anything else is OBJ (as scene format
// 1 reads every file).
enum class MeshFileKind : std::uint8_t { obj, ply, stl, gltf };
RASTER_API MeshFileKind mesh_file_kind(const std::filesystem::path& file);

// The file's geometry as one mesh: load_obj, load_ply or load_stl, by
// mesh_file_kind(file); a glTF file's parts merged with their node
// transforms applied (merge_parts).
RASTER_API Mesh load_mesh_file(const std::filesystem::path& file, const LoadOptions& options = {});

// A texture from 8-bit RGBA texels as image files store them (rows from the
// top, 4 bytes per texel): decoded from sRGB when `srgb` (alpha is linear),
// flipped to OpenGL's row order, and with its mipmap chain built when
// `filter` is trilinear (each level the 2 x 2 box of the one above in linear
// space, as the format specifies). Throws raster::Error for a size out of
// the limits above or a span of another length.
RASTER_API Texture make_texture(int width, int height, std::span<const std::uint8_t> rgba, bool srgb,
                                TextureFilter filter = TextureFilter::trilinear,
                                TextureWrap wrap_s = TextureWrap::repeat, TextureWrap wrap_t = TextureWrap::repeat);

// Sets every level's `packed` texels from its `texels` (TextureLevel).
RASTER_API void pack_texture_levels(Texture& texture);

// A PNG or JPEG file (by content, decoded with stb_image) as make_texture
// makes it. Throws InputError(FILE, "open", ...) if it cannot be read or is
// larger than `max_bytes` (0: max_obj_file_bytes), InputError(FILE, "image",
// "expected a PNG or JPEG image ...") if it cannot be decoded or is past the
// limits.
RASTER_API Texture load_texture(const std::filesystem::path& file, bool srgb,
                                TextureFilter filter = TextureFilter::trilinear, std::uintmax_t max_bytes = 0);

// One part of a model: a mesh drawn with one material, placed by `transform`
// (the file's own node transforms, object space of the file to the model's).
// The mesh is a view whose shared pointer owns what it shows: share_mesh()
// for a Mesh, or shared_ptr's aliasing constructor for arrays kept by
// another owner (std::shared_ptr<const MeshView>(owner, &owner->view)), as
// the Python package does for numpy arrays.
struct ModelPart {
    std::shared_ptr<const MeshView> mesh;  // never null; parts of one glTF mesh used by several nodes share it
    SurfaceMaterial material;
    glm::mat4 transform{1.0f};
};

// A ModelPart's mesh: `mesh` moved into the pointer's own allocation, with
// its view.
RASTER_API std::shared_ptr<const MeshView> share_mesh(Mesh mesh);

// What a mesh file yields: its parts in file order (a glTF primitive of a
// node of the default scene, an OBJ `usemtl` group, the whole of a PLY or
// STL file), at least one.
struct Model {
    std::vector<ModelPart> parts;
    // Whether the file brought materials of its own (MTL, glTF materials);
    // false: every part has the default SurfaceMaterial.
    bool has_materials = false;

    std::size_t triangle_count() const;
};

// Reads a mesh file, by mesh_file_kind(file), into parts with their
// materials: glTF 2.0 (load_gltf), OBJ (load_obj_model), PLY and STL (one
// part, the default material). Errors as each reader's.
RASTER_API Model load_model(const std::filesystem::path& file, const LoadOptions& options = {});

// Reads a glTF 2.0 file, JSON (.gltf) or binary (.glb, told apart by its
// magic): the default scene's nodes (or scene 0's, or every root node when
// the file has no scene), each node's matrix or TRS, every triangle
// primitive, indexed or not, with POSITION, NORMAL, TEXCOORD_0 and COLOR_0
// of any component type the specification allows, its material as
// docs/mesh-files.md maps it and its PNG or JPEG images. Buffers and images
// may be embedded (GLB), data URIs, or files relative to `file` (absolute
// paths and other URI schemes are refused). Throws InputError(FILE, PLACE,
// ...) with PLACE a JSON pointer ("/accessors/3/count") or "byte N" of a GLB,
// for anything malformed, out of range or past `options`' limits (file size,
// vertices per primitive, triangles in all), and for a node hierarchy with a
// cycle; InputError(FILE, "open", ...) if a file cannot be read.
RASTER_API Model load_gltf(const std::filesystem::path& file, const LoadOptions& options = {});
// The same from the file's bytes (not copied); `file` names it in messages
// and its folder resolves the files it names (it need not exist).
RASTER_API Model parse_gltf(std::string_view bytes, const std::filesystem::path& file, const LoadOptions& options = {});

// Reads an OBJ file as load_obj does, and its `mtllib` files (relative to
// it): one part per `usemtl` material, in the order of first use (faces
// before any usemtl: the default material), each with its own vertices, one
// per distinct (position, normal, texture coordinate); texture coordinates
// from `vt` (a corner without one: (0, 0)), vertex colors from
// `v x y z r g b` (sRGB-encoded, decoded to linear; vertices without one
// white), MTL materials and their maps as docs/mesh-files.md maps them.
// Throws InputError(OBJ or MTL FILE, "line N", ...) as load_obj, also for an
// MTL file or texture that cannot be read (at the line naming it) and a
// usemtl naming no material; a texture that is not a PNG or JPEG image:
// InputError(IMAGE, "image", ...).
RASTER_API Model load_obj_model(const std::filesystem::path& file, const LoadOptions& options = {});

// One mesh of every part, each part's positions and normals moved by its
// transform (normals by its inverse transpose, renormalized); texture
// coordinates and colors are kept when every part has them.
RASTER_API Mesh merge_parts(const Model& model);

// Smooth, area-weighted vertex normals of `mesh`'s positions and indices,
// one per position: each vertex gets the normalized sum of the un-normalized
// cross products of its triangles, or (0, 1, 0) if that sum is zero. Throws
// raster::Error if the index count is not a multiple of 3 or an index is out
// of range.
RASTER_API std::vector<glm::vec3> vertex_normals(const MeshView& mesh);

// Sets mesh.normals to vertex_normals(mesh) (existing normals are replaced);
// throws as it does, leaving `mesh` unchanged.
RASTER_API void compute_vertex_normals(Mesh& mesh);

// Thrown by the make_* functions for an argument out of range. what() reads
// "make_sphere: stacks: expected an integer from 2 to 16384, got 1"; the
// scene reader turns it into an InputError at the JSON path of parameter(),
// quoting the value as the file spells it.
class RASTER_API PrimitiveArgumentError : public Error {
public:
    PrimitiveArgumentError(const std::string& function, std::string parameter, std::string expected,
                           const std::string& got)
        : Error(function + ": " + parameter + ": " + expected + ", got " + got),
          parameter_(std::move(parameter)),
          expected_(std::move(expected)) {}

    const std::string& parameter() const { return parameter_; }  // named as in the scene format
    const std::string& expected() const { return expected_; }    // "expected ..."

private:
    std::string parameter_, expected_;
};

// Grid resolution limits of the primitives. The upper bound keeps every vertex
// index of the largest grid, (16384 + 1)^2, well inside 32 bits.
inline constexpr int min_sphere_stacks = 2;  // one stack would be all poles
inline constexpr int min_segments = 3;       // sphere slices, torus rings and sides
inline constexpr int min_plane_divisions = 1;
inline constexpr int max_segments = 16384;

// Procedural meshes with unit normals and counter-clockwise (outward-facing)
// triangles, built as docs/scene-format.md, "Procedural primitives" says.
// Sizes are in world units and must be finite and > 0; counts must lie within
// the limits above. Throw PrimitiveArgumentError otherwise.

// A UV sphere of `radius` centered at the origin, poles on the Y axis:
// `stacks` bands from pole to pole (>= min_sphere_stacks), `slices` around
// (>= min_segments).
RASTER_API Mesh make_sphere(float radius, int stacks, int slices);
// A square of side `size` in the XZ plane (y = 0) centered at the origin,
// facing +Y, split into `divisions` x `divisions` quads (>= min_plane_divisions).
RASTER_API Mesh make_plane(float size, int divisions);
// An axis-aligned cube of side `size` centered at the origin, with flat
// faces (24 vertices, 12 triangles).
RASTER_API Mesh make_cube(float size);
// A torus in the XZ plane around the Y axis: `major` is the distance from
// the center to the tube's center, `minor` the tube's radius; `rings`
// segments around the Y axis and `sides` around the tube (both >= min_segments).
RASTER_API Mesh make_torus(float major, float minor, int rings, int sides);

}  // namespace raster
