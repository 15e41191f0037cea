// Every public header, compiled with the warnings a consumer may turn on
// (tests/CMakeLists.txt): they are not -isystem for pkg-config users, so a
// warning in an inline function is theirs to see.
#include "raster/batch.hpp"
#include "raster/bounds.hpp"
#include "raster/buffer_io.hpp"
#include "raster/error.hpp"
#include "raster/export.hpp"
#include "raster/framebuffer.hpp"
#include "raster/image_io.hpp"
#include "raster/isa.hpp"
#include "raster/limits.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "raster/types.hpp"
#include "raster/version.hpp"
#include "raster/view.hpp"
