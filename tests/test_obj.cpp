// The OBJ reader and smooth normals (raster/include/raster/mesh_io.hpp).
#include <doctest/doctest.h>

#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "input_error.hpp"
#include "raster/mesh_io.hpp"
#include "scene/mesh_reading.hpp"

using raster::Mesh;
using raster::parse_obj;

namespace {

const std::string data = RASTER_TEST_DATA;

std::optional<raster::InputError> obj_error(const std::string& text) {
    return input_error([&] { parse_obj(text, "test.obj"); });
}

bool near(const glm::vec3& a, const glm::vec3& b, float tolerance = 1e-6f) { return glm::length(a - b) <= tolerance; }

const std::string square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

}  // namespace

TEST_CASE("obj: a face of plain indices keeps one vertex per v and gets smooth normals") {
    const Mesh mesh = parse_obj(square + "v 5 5 5\nf 1 2 3\n", "t.obj");
    CHECK(mesh.positions.size() == 5);  // the unused vertex stays
    CHECK(mesh.positions[1] == glm::vec3(1, 0, 0));
    CHECK(mesh.indices == std::vector<std::uint32_t>{0, 1, 2});
    REQUIRE(mesh.normals.size() == 5);
    CHECK(mesh.normals[0] == glm::vec3(0, 0, 1));
    CHECK(mesh.normals[4] == glm::vec3(0, 1, 0));  // in no triangle
}

TEST_CASE("obj: polygons become fans from their first vertex") {
    const Mesh mesh = parse_obj(square + "v 0.5 2 0\nf 1 2 3 5 4\n", "t.obj");
    CHECK(mesh.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 4, 0, 4, 3});
}

TEST_CASE("obj: every face form") {
    const std::string vt = "vt 0 0\nvt 1 0\nvt 1 1\n";
    const std::string vn = "vn 0 0 2\nvn 0 0 -1\n";
    SUBCASE("i/t") {
        const Mesh mesh = parse_obj(square + vt + "f 1/1 2/2 3/3\n", "t.obj");
        CHECK(mesh.positions.size() == 4);
        CHECK(mesh.indices == std::vector<std::uint32_t>{0, 1, 2});
        CHECK(mesh.normals[0] == glm::vec3(0, 0, 1));
    }
    SUBCASE("i//n: one output vertex per distinct (position, normal) pair") {
        const Mesh mesh = parse_obj(square + vn + "f 1//1 2//1 3//1\nf 1//2 3//2 2//2\nf 1//1 3//1 4//1\n", "t.obj");
        // (1,1) (2,1) (3,1) (1,2) (3,2) (2,2) (4,1)
        REQUIRE(mesh.positions.size() == 7);
        CHECK(mesh.indices == std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 0, 2, 6});
        CHECK(mesh.positions[3] == glm::vec3(0, 0, 0));
        CHECK(mesh.positions[6] == glm::vec3(0, 1, 0));
        CHECK(mesh.normals[0] == glm::vec3(0, 0, 1));  // the file's normal, normalized
        CHECK(mesh.normals[3] == glm::vec3(0, 0, -1));
    }
    SUBCASE("i/t/n") {
        const Mesh mesh = parse_obj(square + vt + vn + "f 1/1/2 2/2/2 3/3/2\n", "t.obj");
        REQUIRE(mesh.positions.size() == 3);
        CHECK(mesh.positions[2] == glm::vec3(1, 1, 0));
        CHECK(mesh.normals[2] == glm::vec3(0, 0, -1));
    }
}

TEST_CASE("obj: negative indices count back from the last element defined so far") {
    const Mesh mesh = parse_obj(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1 0 0\nf -3//-1 -2//-1 -1//-1\n"
        "v 0 0 1\nv 1 0 1\nv 0 1 1\nvn 0 1 0\nf -3//-1 -2//-1 -1//-1\nf 1//1 -1//2 -6//-2\n",
        "t.obj");
    // The last face's pairs (1, 1), (6, 2), (1, 1) all exist already.
    REQUIRE(mesh.positions.size() == 6);
    CHECK(mesh.indices == std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 0, 5, 0});
    CHECK(mesh.positions[3] == glm::vec3(0, 0, 1));
    CHECK(mesh.normals[2] == glm::vec3(1, 0, 0));
    CHECK(mesh.normals[3] == glm::vec3(0, 1, 0));
    CHECK(mesh.positions[5] == glm::vec3(0, 1, 1));
}

TEST_CASE("obj: other records, comments, blank lines, CRLF and tabs are skipped") {
    const Mesh mesh = parse_obj(
        "# header\r\nmtllib a.mtl\r\no thing # named\r\ng group\r\n\r\n"
        "v\t+1 0 0 1\r\nv 0 1e0 0 0.5 0.5 0.5\r\n  v 0 0 -1.5e-1 # tip\r\n"
        "vt 0 0\r\nvp 0.5\r\ns 1\r\nusemtl red\r\nl 1 2\r\nf 1 2 3\r\n",
        "t.obj");
    REQUIRE(mesh.positions.size() == 3);
    CHECK(mesh.positions[0] == glm::vec3(1, 0, 0));
    CHECK(mesh.positions[1] == glm::vec3(0, 1, 0));
    CHECK(mesh.positions[2] == glm::vec3(0, 0, -0.15f));
    CHECK(mesh.triangle_count() == 1);
}

TEST_CASE("obj: if only some faces have normals, all normals are computed") {
    const Mesh mesh = parse_obj(square + "vn 1 0 0\nf 1//1 2//1 3//1\nf 1 3 4\n", "t.obj");
    CHECK(mesh.positions.size() == 4);
    CHECK(mesh.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
    for (const glm::vec3& n : mesh.normals) CHECK(n == glm::vec3(0, 0, 1));
}

TEST_CASE("obj: a zero vn becomes +Y; vn are normalized") {
    const Mesh mesh = parse_obj(square + "vn 0 0 0\nvn 3 4 0\nf 1//1 2//2 3//2\n", "t.obj");
    CHECK(mesh.normals[0] == glm::vec3(0, 1, 0));
    CHECK(near(mesh.normals[1], glm::vec3(0.6f, 0.8f, 0)));
}

TEST_CASE("obj: a file without faces is an empty mesh") {
    const Mesh mesh = parse_obj(square, "t.obj");
    CHECK(mesh.positions.size() == 4);
    CHECK(mesh.indices.empty());
}

TEST_CASE("obj: errors name the file, the line and what was expected") {
    struct Case {
        std::string text, place, message;
    };
    const Case cases[] = {
        {"v 0 0 0\nv 1 x 0\n", "line 2", "expected a number, got 'x'"},
        {"v 0 0 0\nv 1 1.5.2 0\n", "line 2", "expected a number, got '1.5.2'"},
        {"v 0 0 nan\n", "line 1", "expected a number, got 'nan'"},
        {"v 0 0 1e39\n", "line 1", "expected a number, got '1e39'"},
        {"v 0 0\n", "line 1", "expected 3 coordinates (x y z), got 2"},
        {"v 0 0 0 w\n", "line 1", "expected a number, got 'w'"},
        {"vn 0 1\n", "line 1", "expected 3 normal components (x y z), got 2"},
        {"vn 0 1 0 1\n", "line 1", "expected 3 normal components (x y z), got more: '1'"},
        {square + "f 1 2\n", "line 5", "expected a face with at least 3 vertices, got 2"},
        {square + "f\n", "line 5", "expected a face with at least 3 vertices, got 0"},
        {square + "f 1 2 0\n", "line 5",
         "expected a position index from 1 to 4 or from -1 to -4 (the positions defined so far), got 0"},
        {square + "f 1 2 5\n", "line 5",
         "expected a position index from 1 to 4 or from -1 to -4 (the positions defined so far), got 5"},
        {square + "f 1 2 -5\n", "line 5",
         "expected a position index from 1 to 4 or from -1 to -4 (the positions defined so far), got -5"},
        {"f 1 2 3\nv 0 0 0\n", "line 1",
         "expected a position index referring to an earlier record, got 1 but no position is defined before this line"},
        {square + "vn 0 0 1\nf 1//1 2//1 3//2\n", "line 6",
         "expected a normal index from 1 to 1 or from -1 to -1 (the normals defined so far), got 2"},
        {square + "f 1/1 2/1 3/1\n", "line 5",
         "expected a texture coordinate index referring to an earlier record, got 1 but no texture coordinate is "
         "defined before this line"},
        {square + "f 1 2 x\n", "line 5", "expected a position index (an integer), got 'x'"},
        {square + "f 1 2 3.0\n", "line 5", "expected a position index (an integer), got '3.0'"},
        {square + "f 1 2 3/\n", "line 5", "expected a texture coordinate index (an integer), got '' in '3/'"},
        {square + "f 1 2 3//\n", "line 5", "expected a normal index (an integer), got '' in '3//'"},
        {square + "f 1 2 99999999999999999999\n", "line 5",
         "expected a position index (an integer), got '99999999999999999999'"},
        {square + "vt 0 0\nf 1/1 2/x 3/1\n", "line 6",
         "expected a texture coordinate index (an integer), got 'x' in '2/x'"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.text);
        const auto e = obj_error(c.text);
        REQUIRE(e);
        CHECK(e->file() == "test.obj");
        CHECK(e->place() == c.place);
        CHECK(e->message() == c.message);
        CHECK(std::string(e->what()) == "test.obj: " + c.place + ": " + c.message);
    }
}

TEST_CASE("obj: load_obj reads a file, and names it in errors") {
    const Mesh mesh = raster::load_obj(data + "/quad.obj");
    CHECK(mesh.positions.size() == 4);
    CHECK(mesh.triangle_count() == 2);
    for (const glm::vec3& n : mesh.normals) CHECK(n == glm::vec3(0, 0, 1));

    const auto bad_index = input_error([] { raster::load_obj(data + "/bad_index.obj"); });
    REQUIRE(bad_index);
    CHECK(bad_index->file() == data + "/bad_index.obj");
    CHECK(bad_index->place() == "line 4");
    CHECK(bad_index->message().find("got 4") != std::string::npos);

    const auto bad_number = input_error([] { raster::load_obj(data + "/bad_number.obj"); });
    REQUIRE(bad_number);
    CHECK(bad_number->place() == "line 3");
    CHECK(bad_number->message() == "expected a number, got '1.5.2'");

    const auto short_face = input_error([] { raster::load_obj(data + "/two_vertex_face.obj"); });
    REQUIRE(short_face);
    CHECK(short_face->place() == "line 5");

    const auto missing = input_error([] { raster::load_obj(data + "/no_such.obj"); });
    REQUIRE(missing);
    CHECK(missing->file() == data + "/no_such.obj");
    CHECK(missing->place() == "open");
    CHECK(missing->message() == "cannot read file: No such file or directory");

    const auto directory = input_error([] { raster::load_obj(data); });
    REQUIRE(directory);
    CHECK(directory->message() == "cannot read file: Is a directory");
}

TEST_CASE("compute_vertex_normals: area-weighted sum of face normals") {
    // Vertex 0 is shared by a triangle of twice-area 4 facing +Z and one of
    // twice-area 1 facing +Y: the sum is (0, 1, 4), not the unweighted (0, 1, 1).
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 1}, {1, 0, 0}, {7, 7, 7}, {1, 1, 1}};
    mesh.indices = {0, 1, 2, 0, 3, 4, 6, 6, 6};
    raster::compute_vertex_normals(mesh);
    REQUIRE(mesh.normals.size() == 7);
    CHECK(near(mesh.normals[0], glm::vec3(0, 1, 4) / std::sqrt(17.0f)));
    CHECK(mesh.normals[1] == glm::vec3(0, 0, 1));
    CHECK(mesh.normals[3] == glm::vec3(0, 1, 0));
    CHECK(mesh.normals[5] == glm::vec3(0, 1, 0));  // in no triangle
    CHECK(mesh.normals[6] == glm::vec3(0, 1, 0));  // only in a degenerate one

    SUBCASE("opposite faces cancel to the fallback") {
        Mesh flat;
        flat.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
        flat.indices = {0, 1, 2, 0, 2, 1};
        raster::compute_vertex_normals(flat);
        CHECK(flat.normals[0] == glm::vec3(0, 1, 0));
    }
    SUBCASE("huge coordinates do not overflow") {
        Mesh big;
        big.positions = {{0, 0, 0}, {1e30f, 0, 0}, {0, 1e30f, 0}};
        big.indices = {0, 1, 2};
        raster::compute_vertex_normals(big);
        CHECK(big.normals[0] == glm::vec3(0, 0, 1));
    }
    SUBCASE("bad indices are refused") {
        Mesh bad;
        bad.positions = {{0, 0, 0}};
        bad.indices = {0, 0, 1};
        CHECK_THROWS_AS(raster::compute_vertex_normals(bad), raster::Error);
        bad.indices = {0, 0};
        CHECK_THROWS_AS(raster::compute_vertex_normals(bad), raster::Error);
    }
}

TEST_CASE("obj: a 100k-line file") {
    // A 200 x 250 grid: 50k positions and 50k quads, about 100k lines.
    const int w = 200, h = 250;
    std::string text;
    for (int i = 0; i < h; ++i) {
        for (int j = 0; j < w; ++j) text += "v " + std::to_string(j * 0.01) + " 0 " + std::to_string(i * 0.01) + "\n";
    }
    for (int i = 0; i + 1 < h; ++i) {
        for (int j = 0; j + 1 < w; ++j) {
            const int a = i * w + j + 1;
            text += "f " + std::to_string(a) + " " + std::to_string(a + w) + " " + std::to_string(a + w + 1) + " " +
                    std::to_string(a + 1) + "\n";
        }
    }
    const auto start = std::chrono::steady_clock::now();
    const Mesh mesh = parse_obj(text, "grid.obj");
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    MESSAGE("parsed ", text.size() / 1024, " KiB in ", ms, " ms");
    CHECK(mesh.positions.size() == std::size_t(w * h));
    CHECK(mesh.triangle_count() == std::size_t(2 * (w - 1) * (h - 1)));
    std::size_t not_up = 0;
    for (const glm::vec3& n : mesh.normals) not_up += !near(n, glm::vec3(0, 1, 0), 1e-5f);
    CHECK(not_up == 0);
}

// The readers' number words (mesh_reading.hpp) against std::from_chars, the
// oracle they must equal bit for bit: the same acceptance, and the same
// double (so the same float) for every word, on the forms their fast paths
// take, the ones they leave to from_chars and malformed ones.
TEST_CASE("OBJ number words read as std::from_chars reads them") {
    std::mt19937_64 random(20261225);
    const auto pick = [&](std::string_view from) { return from[random() % from.size()]; };
    const auto digits = [&](int most) {
        std::string d;
        for (int n = int(random() % std::uint64_t(most + 1)); n > 0; --n) d += pick("0123456789");
        return d;
    };
    std::vector<std::string> words = {"0",
                                      "-0",
                                      "-0.0",
                                      ".5",
                                      "5.",
                                      "-.5",
                                      "1e",
                                      "1e+",
                                      "1e-5",
                                      "1E22",
                                      "1e23",
                                      "1e-22",
                                      "1e-23",
                                      "9007199254740993",
                                      "9007199254740992",
                                      "-",
                                      ".",
                                      "+1",
                                      "inf",
                                      "nan",
                                      "1.2.3",
                                      "1e5x",
                                      "0x1p3",
                                      "1e-400",
                                      "1e400",
                                      "00012",
                                      "1e0005",
                                      "123456789012345678901234",
                                      "4.35",
                                      "0.1"};
    for (int k = 0; k < 300000; ++k) {
        std::string w;
        if (random() % 8 == 0) w += '-';
        w += digits(12);
        if (random() % 3 != 0) {
            w += '.';
            w += digits(12);
        }
        if (random() % 4 == 0) {
            w += pick("eE");
            if (random() % 2 == 0) w += pick("+-");
            w += digits(3);
        }
        if (random() % 50 == 0) w.insert(random() % (w.size() + 1), 1, pick(".-+e x"));
        words.push_back(w);
    }
    std::size_t mismatches = 0;
    for (const std::string& w : words) {
        double expected = 0.0, got = 0.0;
        const auto [end, error] = std::from_chars(w.data(), w.data() + w.size(), expected);
        const bool accepted = !w.empty() && error == std::errc() && end == w.data() + w.size();
        const bool read = raster::scene::parse_double(w, got);
        if (read != accepted ||
            (accepted && std::bit_cast<std::uint64_t>(got) != std::bit_cast<std::uint64_t>(expected))) {
            if (++mismatches <= 5) MESSAGE("double word '" << w << "'");
        }
        long long expected_integer = 0, got_integer = 0;
        const auto [end_i, error_i] = std::from_chars(w.data(), w.data() + w.size(), expected_integer);
        const bool integer = !w.empty() && error_i == std::errc() && end_i == w.data() + w.size();
        if (raster::scene::parse_integer(w, got_integer) != integer || (integer && got_integer != expected_integer)) {
            if (++mismatches <= 5) MESSAGE("integer word '" << w << "'");
        }
    }
    CHECK(mismatches == 0);
}
