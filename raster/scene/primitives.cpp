// The scene format's procedural primitives, built exactly as
// docs/scene-format.md ("Procedural primitives") prescribes, vertex by vertex
// and triangle by triangle, so that two renderers of one scene draw the same
// triangles. Angles, sines and positions are computed in double and rounded
// once to float, so the floats are as close to the formulas as they can be.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "raster/mesh_io.hpp"

namespace raster {
namespace {

constexpr double pi = std::numbers::pi;

std::string shortest(float value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

void check_size(const char* function, const char* parameter, float value) {
    if (!(std::isfinite(value) && value > 0.0f)) {
        throw PrimitiveArgumentError(function, parameter, "expected a finite number > 0", shortest(value));
    }
}

void check_count(const char* function, const char* parameter, int value, int min) {
    if (value < min || value > max_segments) {
        throw PrimitiveArgumentError(
            function, parameter,
            "expected an integer from " + std::to_string(min) + " to " + std::to_string(max_segments),
            std::to_string(value));
    }
}

// The format's quad rule over a grid of (rows + 1) x (columns + 1) vertices
// starting at `first`, row-major: the quad at vertex a = (i, j) becomes
// (a, a+row, a+row+1) and (a, a+row+1, a+1), row = columns + 1.
void add_grid_triangles(Mesh& mesh, std::uint32_t first, int rows, int columns) {
    const std::uint32_t row = std::uint32_t(columns) + 1;
    for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < columns; ++j) {
            const std::uint32_t a = first + std::uint32_t(i) * row + std::uint32_t(j);
            mesh.indices.insert(mesh.indices.end(), {a, a + row, a + row + 1, a, a + row + 1, a + 1});
        }
    }
}

void reserve(Mesh& mesh, std::size_t vertices, std::size_t triangles) {
    mesh.positions.reserve(vertices);
    mesh.normals.reserve(vertices);
    mesh.uvs.reserve(vertices);
    mesh.indices.reserve(3 * triangles);
}

}  // namespace

Mesh make_sphere(float radius, int stacks, int slices) {
    check_size("make_sphere", "radius", radius);
    check_count("make_sphere", "stacks", stacks, min_sphere_stacks);
    check_count("make_sphere", "slices", slices, min_segments);
    Mesh mesh;
    reserve(mesh, std::size_t(stacks + 1) * std::size_t(slices + 1), 2 * std::size_t(stacks) * std::size_t(slices));
    for (int i = 0; i <= stacks; ++i) {
        const double theta = pi * i / stacks;
        for (int j = 0; j <= slices; ++j) {
            const double phi = 2.0 * pi * j / slices;
            glm::dvec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
            // sin(pi) is not 0 in floating point; the format fixes the poles
            // to exactly +Y and -Y.
            if (i == 0) n = glm::dvec3(0.0, 1.0, 0.0);
            if (i == stacks) n = glm::dvec3(0.0, -1.0, 0.0);
            mesh.normals.emplace_back(n);
            mesh.positions.emplace_back(double(radius) * n);
            mesh.uvs.emplace_back(double(j) / slices, 1.0 - double(i) / stacks);
        }
    }
    // The pole rows yield zero-area triangles; the format keeps them.
    add_grid_triangles(mesh, 0, stacks, slices);
    return mesh;
}

Mesh make_plane(float size, int divisions) {
    check_size("make_plane", "size", size);
    check_count("make_plane", "divisions", divisions, min_plane_divisions);
    Mesh mesh;
    const std::size_t side = std::size_t(divisions) + 1;
    reserve(mesh, side * side, 2 * std::size_t(divisions) * std::size_t(divisions));
    const double s = size;
    for (int i = 0; i <= divisions; ++i) {
        for (int j = 0; j <= divisions; ++j) {
            mesh.positions.emplace_back(-s / 2 + s * j / divisions, 0.0, -s / 2 + s * i / divisions);
            mesh.normals.emplace_back(0.0f, 1.0f, 0.0f);
            mesh.uvs.emplace_back(double(j) / divisions, 1.0 - double(i) / divisions);
        }
    }
    add_grid_triangles(mesh, 0, divisions, divisions);
    return mesh;
}

// Six faces in the order +X, -X, +Y, -Y, +Z, -Z, each a 2 x 2 grid with its
// own normal. The face with normal +e_k has rows along e_(k+1) and columns
// along e_(k+2) (indices mod 3), so row x column = +e_k and the quad rule
// winds it counter-clockwise seen from outside; the -e_k face swaps the two.
// The +Y face is then laid out like `plane`. The format leaves this order open
// (docs/scene-format.md, "Readings of the spec").
Mesh make_cube(float size) {
    check_size("make_cube", "size", size);
    Mesh mesh;
    reserve(mesh, 24, 12);
    const float h = size / 2;
    for (int k = 0; k < 3; ++k) {
        for (const float sign : {1.0f, -1.0f}) {
            glm::vec3 normal(0.0f), along_rows(0.0f), along_columns(0.0f);
            normal[k] = sign;
            along_rows[sign > 0 ? (k + 1) % 3 : (k + 2) % 3] = 1.0f;
            along_columns[sign > 0 ? (k + 2) % 3 : (k + 1) % 3] = 1.0f;
            // Texture coordinates: the face seen from outside with `up` up
            // (+Y, but -Z on the +Y face and +Z on the -Y face), its lower
            // left corner (0, 0).
            glm::vec3 up(0.0f, 1.0f, 0.0f);
            if (k == 1) up = glm::vec3(0.0f, 0.0f, -sign);
            const glm::vec3 right = glm::cross(up, normal);
            const std::uint32_t first = std::uint32_t(mesh.positions.size());
            for (const float i : {-1.0f, 1.0f}) {
                for (const float j : {-1.0f, 1.0f}) {
                    const glm::vec3 corner = normal + i * along_rows + j * along_columns;
                    mesh.positions.push_back(h * corner);
                    mesh.normals.push_back(normal);
                    mesh.uvs.emplace_back((glm::dot(corner, right) + 1.0f) / 2.0f,
                                          (glm::dot(corner, up) + 1.0f) / 2.0f);
                }
            }
            add_grid_triangles(mesh, first, 1, 1);
        }
    }
    return mesh;
}

// The format gives vertex (i, j) but not the grid's extent; like the sphere it
// is (rings + 1) x (sides + 1), the seam duplicated, so the quad rule with
// row = sides + 1 applies unchanged: 2 x rings x sides triangles.
Mesh make_torus(float major, float minor, int rings, int sides) {
    check_size("make_torus", "major", major);
    check_size("make_torus", "minor", minor);
    check_count("make_torus", "rings", rings, min_segments);
    check_count("make_torus", "sides", sides, min_segments);
    Mesh mesh;
    reserve(mesh, std::size_t(rings + 1) * std::size_t(sides + 1), 2 * std::size_t(rings) * std::size_t(sides));
    for (int i = 0; i <= rings; ++i) {
        const double u = 2.0 * pi * i / rings;
        for (int j = 0; j <= sides; ++j) {
            const double v = 2.0 * pi * j / sides;
            const double ring = double(major) + double(minor) * std::cos(v);
            mesh.positions.emplace_back(ring * std::cos(u), double(minor) * std::sin(v), -ring * std::sin(u));
            mesh.normals.emplace_back(std::cos(v) * std::cos(u), std::sin(v), -std::cos(v) * std::sin(u));
            mesh.uvs.emplace_back(double(i) / rings, double(j) / sides);
        }
    }
    add_grid_triangles(mesh, 0, rings, sides);
    return mesh;
}

}  // namespace raster
