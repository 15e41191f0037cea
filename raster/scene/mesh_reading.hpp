// What the mesh file readers (obj.cpp, ply.cpp, stl.cpp) share: unit normals
// that never become NaN, words of a text format with their line for errors,
// and numbers of a binary format in either byte order with their offset.
#pragma once

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "raster/error.hpp"
#include "raster/mesh_io.hpp"

namespace raster::scene {

// Mesh normals are unit vectors; a zero sum (a vertex in no triangle, or only
// in degenerate ones) or a zero normal gets +Y rather than NaN. Normalized in
// double, where the length of float components cannot overflow.
inline glm::vec3 unit_or_up(const glm::dvec3& v) {
    const double length = glm::length(v);
    return length > 0.0 && std::isfinite(length) ? glm::vec3(v / length) : glm::vec3(0.0f, 1.0f, 0.0f);
}

// The sRGB transfer curve's inverse, for display values clamped to [0, 1].
inline float srgb_to_linear(double encoded) {
    const double c = std::clamp(encoded, 0.0, 1.0);
    return float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}

// Calls line(LINE, NUMBER) for each line of `text`, without its '\n',
// numbered from 1.
template <class Line>
void for_each_line(std::string_view text, Line&& line) {
    std::size_t number = 0;
    for (std::size_t begin = 0; begin < text.size();) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string_view::npos) end = text.size();
        line(text.substr(begin, end - begin), ++number);
        begin = end + 1;
    }
}

// A model of one part with the default material (a PLY or STL file, a
// primitive, an OBJ file read for its geometry only).
inline Model one_part(Mesh mesh) {
    Model model;
    model.parts.push_back({share_mesh(std::move(mesh)), {}, glm::mat4(1.0f)});
    return model;
}

// A word as a message shows it: quoted, cut at 40 characters.
inline std::string quote(std::string_view word) {
    if (word.empty()) return "the end of the file";
    // Appended, not `"\"" + std::string(...)`: GCC 12 warns falsely
    // (-Wrestrict) on that concatenation once inlined into some readers.
    std::string text(1, '"');
    text.append(word.substr(0, 40));
    text += word.size() > 40 ? "...\"" : "\"";
    return text;
}

// `word` as std::from_chars reads a whole decimal word into a double
// (correctly rounded); false unless all of it is a number. The common form,
// an optional '-', at most 19 digits around an optional '.' and an optional
// exponent, whose digits are below 2^53 and whose power of ten p is exact in
// double (|p| <= 22), is one IEEE multiply or divide of exact operands and
// so rounds as from_chars does (Clinger's fast path); every other word goes
// to from_chars. A text mesh is mostly such numbers, and from_chars took
// about 190 instructions each (docs/mesh-files.md, "Reading speed").
inline bool parse_double(std::string_view word, double& value) {
    const auto slow = [&] {
        const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
        return error == std::errc() && end == word.data() + word.size() && !word.empty();
    };
    static constexpr double powers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    std::size_t i = 0;
    const bool negative = i < word.size() && word[i] == '-';
    i += negative;
    std::uint64_t digits = 0;
    int count = 0, fraction = 0;
    bool point = false;
    for (; i < word.size(); ++i) {
        const char c = word[i];
        if (c >= '0' && c <= '9') {
            digits = digits * 10 + std::uint64_t(c - '0');
            ++count;
            fraction += point;
        } else if (c == '.' && !point) {
            point = true;
        } else {
            break;
        }
    }
    int exponent = 0;
    if (i < word.size() && (word[i] == 'e' || word[i] == 'E')) {
        std::size_t j = i + 1;
        const bool below = j < word.size() && word[j] == '-';
        j += below || (j < word.size() && word[j] == '+');
        const std::size_t first = j;
        for (; j < word.size() && word[j] >= '0' && word[j] <= '9' && j - first < 4; ++j)
            exponent = exponent * 10 + (word[j] - '0');
        if (j == first) return slow();
        exponent = below ? -exponent : exponent;
        i = j;
    }
    const int power = exponent - fraction;
    if (i != word.size() || count == 0 || count > 19 || digits > (std::uint64_t(1) << 53) || power < -22 || power > 22)
        return slow();
    const double mantissa = double(digits);
    value = power < 0 ? mantissa / powers[-power] : mantissa * powers[power];
    if (negative) value = -value;
    return true;
}

// `word` as std::from_chars reads a whole decimal integer into a long long;
// false unless all of it is one. Up to 18 digits are exact in the loop;
// longer words go to from_chars, which reports their overflow.
inline bool parse_integer(std::string_view word, long long& value) {
    const bool negative = !word.empty() && word[0] == '-';
    const std::string_view digits = word.substr(negative);
    if (digits.empty() || digits.size() > 18) {
        const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
        return error == std::errc() && end == word.data() + word.size() && !word.empty();
    }
    long long v = 0;
    for (const char c : digits) {
        if (c < '0' || c > '9') return false;
        v = v * 10 + (c - '0');
    }
    value = negative ? -v : v;
    return true;
}

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

// The whitespace-separated words of a text, across lines, with the line of
// the last word read for errors: InputError(file, "line N", message).
class WordReader {
public:
    WordReader(std::string_view text, const std::string& file) : text_(text), file_(file) {}

    // The next word, or an empty view at the end of the text.
    std::string_view next() {
        skip_space();
        const std::size_t begin = position_;
        while (position_ < text_.size() && !is_space(text_[position_])) ++position_;
        if (position_ > begin) word_line_ = line_;
        return text_.substr(begin, position_ - begin);
    }

    std::string_view peek() {
        const std::size_t position = position_, line = line_, word_line = word_line_;
        const std::string_view word = next();
        position_ = position;
        line_ = line;
        word_line_ = word_line;
        return word;
    }

    void expect(std::string_view word) {
        const std::string_view got = next();
        if (got != word) fail("expected " + std::string(word) + ", got " + quote(got));
    }

    // Drops the rest of the current line.
    void skip_line() {
        while (position_ < text_.size() && text_[position_] != '\n') ++position_;
    }

    template <class T>
    T number(const char* what = "a number") {
        const std::string_view word = next();
        T value{};
        const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
        if (word.empty() || error != std::errc() || end != word.data() + word.size())
            fail(std::string("expected ") + what + ", got " + quote(word));
        return value;
    }

    glm::vec3 vec3() {
        const float x = number<float>(), y = number<float>(), z = number<float>();
        return {x, y, z};
    }

    // The line of the last word read (so an unexpected end of the text is
    // reported at the last line that has one).
    std::size_t line() const { return word_line_; }

    [[noreturn]] void fail(const std::string& message) const {
        throw InputError(file_, "line " + std::to_string(word_line_), message);
    }

private:
    void skip_space() {
        while (position_ < text_.size() && is_space(text_[position_])) {
            if (text_[position_] == '\n') ++line_;
            ++position_;
        }
    }

    std::string_view text_;
    const std::string& file_;
    std::size_t position_ = 0;
    std::size_t line_ = 1;
    std::size_t word_line_ = 1;
};

// A number of `bytes` at `offset` in the given byte order (the caller has
// checked the bounds).
template <class T>
T load_number(std::string_view bytes, std::size_t offset, bool big_endian) {
    static_assert(std::is_arithmetic_v<T>);
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes.data() + offset, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big)) {
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
}

}  // namespace raster::scene
