// An RGBA8 image to compose demo pictures on: blit rendered panels, draw
// text. Text uses stb_easy_font's vector glyphs (12 units per line), filled
// as solid rectangles `scale` pixels per unit, so captions need no font file.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <raster/framebuffer.hpp>

namespace demo {

// Packed as raster::Framebuffer pixels: R | G << 8 | B << 16 | A << 24.
constexpr std::uint32_t rgb(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    return std::uint32_t(r) | std::uint32_t(g) << 8 | std::uint32_t(b) << 16 | 0xFF000000u;
}

// Height in pixels of one text line at `scale` (stb_easy_font's line advance).
constexpr int line_height(int scale) { return 12 * scale; }

// Width in pixels of one line of printable ASCII at `scale`.
int text_width(std::string_view line, int scale);

// Splits `text` at '\n' and then greedily at spaces so that each line is at
// most `max_width` pixels wide; a single word wider than that stays whole.
std::vector<std::string> wrap_text(std::string_view text, int max_width, int scale);

class Canvas {
public:
    Canvas(int width, int height, std::uint32_t background);

    int width() const { return image_.width(); }
    int height() const { return image_.height(); }

    // Copies `panel` with its top-left corner at (x, y); what falls outside
    // the canvas is dropped.
    void blit(const raster::Framebuffer& panel, int x, int y);
    // Draws one line of printable ASCII with the top of its line box at y;
    // other characters are drawn as '?'. Clipped to the canvas.
    void text(std::string_view line, int x, int y, std::uint32_t color, int scale);

    const raster::Framebuffer& image() const { return image_; }

private:
    void fill(int x0, int y0, int x1, int y1, std::uint32_t color);

    raster::Framebuffer image_;
};

}  // namespace demo
