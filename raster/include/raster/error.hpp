// The error model: every failure is reported by throwing raster::Error (or a
// subclass); no function returns error codes. Messages are meant for users:
// they name the file, the place in it and what was expected. Out of memory is
// reported as std::bad_alloc, as by the standard library.
//
// Exception safety: a call that throws raster::Error for bad input has changed
// nothing (the input is checked before any work starts), unless its
// documentation says otherwise.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

#include "raster/export.hpp"

namespace raster {

// The base of every exception Raster throws. what() is a complete, one-line
// message, e.g. "Renderer::draw: index 7 is 12, expected < 8".
class RASTER_API Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A scene or mesh file that cannot be used. what() reads
// "FILE: PLACE: MESSAGE", PLACE being a JSON path such as `objects[2].mesh`
// (or `top level`), `line 17` in an OBJ file, `line 3, column 9` for
// malformed JSON, or `open` when the file cannot be read at all; MESSAGE says
// what was expected and what was found. An error in a scene's mesh file (or
// a file that names, such as an MTL) adds where the scene names it:
// "FILE: PLACE: MESSAGE (named at SCENE: objects[2].mesh)".
class RASTER_API InputError : public Error {
public:
    InputError(std::string file, std::string place, std::string message)
        : Error(file + ": " + place + ": " + message),
          file_(std::move(file)),
          place_(std::move(place)),
          message_(std::move(message)) {}

    // `cause`, in a file named at `origin` ("FILE: PLACE" of the naming file).
    InputError(const InputError& cause, std::string origin)
        : Error(cause.file_ + ": " + cause.place_ + ": " + cause.message_ + " (named at " + origin + ")"),
          file_(cause.file_),
          place_(cause.place_),
          message_(cause.message_),
          origin_(std::move(origin)) {}

    // The file as it was named to the loader (not made absolute).
    const std::string& file() const { return file_; }
    // Where in the file: a JSON path, "top level", "line N", "line N, column M"
    // or "open".
    const std::string& place() const { return place_; }
    // What was expected, e.g. "expected a number > 0, got -1".
    const std::string& message() const { return message_; }
    // Where the file was named ("scene.json: objects[0].mesh"), or empty.
    const std::string& origin() const { return origin_; }

private:
    std::string file_, place_, message_, origin_;
};

}  // namespace raster
