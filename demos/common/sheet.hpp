// A captioned contact sheet: rendered panels laid out in rows, each with a
// label under it, below a title and a caption, so a demo picture explains
// itself without its code.
#pragma once

#include <string>
#include <vector>

#include <raster/framebuffer.hpp>

namespace demo {

// A rendered image and the label printed under it. A panel with an empty
// image is a note: its label is printed in the panel's place instead (used
// to name a row).
struct Panel {
    raster::Framebuffer image;
    std::string label;
};

struct Sheet {
    std::string title;    // one bright line (wrapped if the sheet is narrow)
    std::string caption;  // what to look for; '\n' starts a new line
    std::vector<std::vector<Panel>> rows;
};

// Layout: columns as wide as their widest image, rows as tall as their
// tallest image plus their longest label; title, caption and labels wrapped
// to their width. A sheet with no images at all is an error.
raster::Framebuffer compose(const Sheet& sheet);

}  // namespace demo
