// The PNG writer's CRC-32 (raster/io/crc32.hpp) against zlib's crc32: the
// check value, every short length at every alignment, and random buffers
// fed whole and in random pieces, through crc32_update (PCLMULQDQ where the
// CPU has it) and through the tables alone.
#include <algorithm>
#include <cstdint>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include <doctest/doctest.h>
#include <zlib.h>

#include "io/crc32.hpp"

namespace {

using Update = std::uint32_t (*)(std::uint32_t, std::span<const unsigned char>);

struct Path {
    const char* name;
    Update update;
};

constexpr Path paths[] = {{"crc32_update", raster::io::crc32_update},
                          {"crc32_update_portable", raster::io::crc32_update_portable}};

std::uint32_t zlib_crc32(std::uint32_t crc, std::span<const unsigned char> bytes) {
    return std::uint32_t(crc32(crc, bytes.data(), uInt(bytes.size())));
}

std::span<const unsigned char> as_bytes(std::string_view text) {
    return {reinterpret_cast<const unsigned char*>(text.data()), text.size()};
}

// 70000 random bytes and 16 more, so that every length up to 70000 can
// start at offsets 0 to 15 (any alignment of the 16-byte loads).
std::vector<unsigned char> random_buffer(std::mt19937& random) {
    std::vector<unsigned char> buffer(70000 + 16);
    std::generate(buffer.begin(), buffer.end(), [&] { return static_cast<unsigned char>(random()); });
    return buffer;
}

}  // namespace

TEST_SUITE("crc32") {

TEST_CASE("crc32 of nothing, of the check string and of a PNG chunk type") {
    for (const Path& path : paths) {
        CAPTURE(path.name);
        CHECK(path.update(0, {}) == 0);
        CHECK(path.update(0x12345678u, {}) == 0x12345678u);
        // The check value of CRC-32/ISO-HDLC (the catalogue of parametrised CRCs).
        CHECK(path.update(0, as_bytes("123456789")) == 0xcbf43926u);
        CHECK(path.update(path.update(0, as_bytes("1234")), as_bytes("56789")) == 0xcbf43926u);
        // Every PNG ends with IEND's empty chunk: its CRC covers the type alone.
        CHECK(path.update(0, as_bytes("IEND")) == 0xae426082u);
    }
    CHECK(zlib_crc32(0, as_bytes("123456789")) == 0xcbf43926u);
}

TEST_CASE("crc32 agrees with zlib's for every length up to 300 at every alignment") {
    // Around the 16-byte steps of the tables and the 64-byte steps and
    // 16-byte tail of the folding.
    std::mt19937 random(3);
    const std::vector<unsigned char> buffer = random_buffer(random);
    for (std::size_t offset = 0; offset < 16; ++offset)
        for (std::size_t size = 0; size <= 300; ++size) {
            const std::span<const unsigned char> bytes = std::span(buffer).subspan(offset, size);
            const std::uint32_t start = std::uint32_t(random());
            const std::uint32_t expected = zlib_crc32(start, bytes);
            for (const Path& path : paths) {
                CAPTURE(path.name);
                CAPTURE(offset);
                CAPTURE(size);
                CHECK(path.update(start, bytes) == expected);
            }
        }
}

TEST_CASE("crc32 agrees with zlib's on random buffers, whole and in random pieces") {
    std::mt19937 random(7);
    const std::vector<unsigned char> buffer = random_buffer(random);
    for (int round = 0; round < 200; ++round) {
        const std::size_t offset = random() % 16, size = random() % 70001;
        const std::uint32_t start = round % 4 == 0 ? 0u : std::uint32_t(random());
        const std::span<const unsigned char> bytes = std::span(buffer).subspan(offset, size);
        const std::uint32_t expected = zlib_crc32(start, bytes);
        for (const Path& path : paths) {
            CAPTURE(path.name);
            CAPTURE(offset);
            CAPTURE(size);
            CHECK(path.update(start, bytes) == expected);
            // Pieces of up to 100 or up to 20000 bytes, some empty.
            std::uint32_t crc = start;
            for (std::size_t at = 0; at < size;) {
                const std::size_t piece = std::min<std::size_t>(size - at, random() % (random() % 2 == 0 ? 101 : 20001));
                crc = path.update(crc, bytes.subspan(at, piece));
                at += piece;
            }
            CHECK(crc == expected);
        }
    }
}

}  // TEST_SUITE("crc32")
