// The error model: every failure is reported by throwing raster::Error (or a
// subclass); no function returns error codes. Messages are meant for users:
// they name the file, the place in it and what was expected.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace raster {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A scene or mesh file that cannot be used. what() reads
// "FILE: PLACE: MESSAGE", PLACE being a JSON path such as `objects[2].mesh`
// or `line 17` for an OBJ file.
class InputError : public Error {
public:
    InputError(std::string file, std::string place, std::string message)
        : Error(file + ": " + place + ": " + message),
          file_(std::move(file)), place_(std::move(place)), message_(std::move(message)) {}

    const std::string& file() const { return file_; }
    const std::string& place() const { return place_; }
    const std::string& message() const { return message_; }

private:
    std::string file_, place_, message_;
};

}  // namespace raster
