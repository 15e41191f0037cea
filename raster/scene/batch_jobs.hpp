// Reading a JOBS file (docs/batch.md): every non-blank line a job, checked
// on its own, so that a bad line fails alone; duplicates found over the
// whole file, so that every shard refuses the same lines.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace raster::scene {

// A JOBS file of a million jobs is tens of megabytes; this bounds a hostile one.
inline constexpr std::uintmax_t max_jobs_file_bytes = std::uintmax_t(1) << 30;
// A job is a flat object with small arrays and one camera object inside.
inline constexpr int max_job_json_depth = 8;

struct Job {
    std::size_t line = 0;                             // 1-based
    std::string error;                                // non-empty: the line is not a job that can run, and why
    std::filesystem::path scene;                      // relative to the JOBS file's folder, resolved
    std::filesystem::path view;                       // a model file instead of a scene (raster/view.hpp), resolved
    std::optional<float> azimuth_deg, elevation_deg;  // a view's camera (ViewOptions)
    std::filesystem::path output;                     // inside the output folder, resolved
    std::filesystem::path depth;                      // the depth map's, likewise; empty: none
    std::filesystem::path normal, object_id, triangle_id;  // the other outputs', likewise
    nlohmann::json camera = nlohmann::json::object();      // the job's camera keys
    std::optional<std::pair<int, int>> size;
    std::optional<int> samples;  // replaces the scene's render.samples
};

// The jobs of `text` in file order, one per non-blank line.
std::vector<Job> parse_jobs(std::string_view text, const std::filesystem::path& jobs_folder,
                            const std::filesystem::path& out);

}  // namespace raster::scene
