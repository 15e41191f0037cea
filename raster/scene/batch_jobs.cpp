// Reading a JOBS file (batch_jobs.hpp).
#include "scene/batch_jobs.hpp"

#include <map>
#include <set>

#include "raster/buffer_io.hpp"
#include "raster/limits.hpp"

namespace raster::scene {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct BadLine {
    std::string message;
};

// One line's JSON: refused with a message if malformed, nested deeper than
// max_job_json_depth (so a hostile line costs bounded memory) or holding a
// key twice in one object (a job must have one meaning).
json parse_line(std::string_view content) {
    std::vector<std::set<std::string>> keys;  // of each open object; empty for arrays
    const auto track = [&](int, json::parse_event_t event, const json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start:
            case json::parse_event_t::array_start:
                if (keys.size() == std::size_t(max_job_json_depth))
                    throw BadLine{"expected at most " + std::to_string(max_job_json_depth) +
                                  " levels of nested arrays and objects, got more"};
                keys.emplace_back();
                break;
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end: keys.pop_back(); break;
            case json::parse_event_t::key:
                if (!keys.back().insert(parsed.get<std::string>()).second)
                    throw BadLine{"duplicate key \"" + parsed.get<std::string>() + "\"; expected each key once"};
                break;
            case json::parse_event_t::value: break;
        }
        return true;
    };
    try {
        return json::parse(content.begin(), content.end(), track);
    } catch (const json::exception&) {
        throw BadLine{"expected a JSON object (a job), got malformed JSON"};
    }
}

std::string describe(const json& value) {
    const std::string text = value.dump();
    return text.size() <= 40 ? text : text.substr(0, 37) + "...";
}

// One line's job, or one with `error` set (the key and what was expected).
// The job's path for an output key (output, depth, normal, object_id,
// triangle_id), or null for another key.
fs::path* output_of(Job& job, const std::string& key) {
    if (key == "output") return &job.output;
    if (key == "depth") return &job.depth;
    if (key == "normal") return &job.normal;
    if (key == "object_id") return &job.object_id;
    if (key == "triangle_id") return &job.triangle_id;
    return nullptr;
}

struct OutputFormat {
    const char* expected;
    bool (*known)(const fs::path&);
};

// What an output key's path must name.
OutputFormat output_format(const std::string& key) {
    if (key == "depth")
        return {"a relative .npy, .exr or .png path", [](const fs::path& p) { return depth_file_kind(p).has_value(); }};
    if (key == "normal")
        return {"a relative .npy or .exr path", [](const fs::path& p) {
                    const auto kind = depth_file_kind(p);
                    return kind == DepthFile::npy || kind == DepthFile::exr;
                }};
    if (key == "object_id" || key == "triangle_id")
        return {"a relative .npy or .png path", [](const fs::path& p) { return id_file_kind(p).has_value(); }};
    return {"a relative .png path", [](const fs::path& p) { return p.extension() == ".png"; }};
}

Job read_job(const json& value, std::size_t line, const fs::path& jobs_folder, const fs::path& out) {
    Job job;
    job.line = line;
    const auto fail = [&](const std::string& message) {
        job.error = message;
        return job;
    };
    if (!value.is_object()) return fail("expected a JSON object (a job), got " + describe(value));
    for (const auto& [key, member] : value.items()) {
        if (key == "scene" || key == "view") {
            if (!member.is_string() || member.get<std::string>().empty())
                return fail(key + ": expected the path of a " + (key == "view" ? "model" : "scene") + " file, got " +
                            describe(member));
            (key == "view" ? job.view : job.scene) = jobs_folder / member.get<std::string>();
        } else if (key == "azimuth" || key == "elevation") {
            const bool elevation = key == "elevation";
            const double limit = elevation ? 90.0 : 360.0;
            if (!member.is_number() || !(member.get<double>() >= -limit && member.get<double>() <= limit))
                return fail(key + ": expected " + (elevation ? "-90 to 90" : "-360 to 360") + " degrees, got " +
                            describe(member));
            (elevation ? job.elevation_deg : job.azimuth_deg) = float(member.get<double>());
        } else if (fs::path* const target = output_of(job, key)) {
            // The color image is a PNG; each other buffer any format its writer knows by its name.
            const auto [expected, known] = output_format(key);
            if (!member.is_string()) return fail(key + ": expected " + expected + ", got " + describe(member));
            const fs::path output = member.get<std::string>();
            if (output.empty() || output.is_absolute() || !known(output))
                return fail(key + ": expected " + expected + ", got " + describe(member));
            for (const fs::path& part : output)
                if (part == "..")
                    return fail(key + ": expected a path inside the output folder, got " + describe(member));
            *target = (out / output).lexically_normal();
        } else if (key == "size") {
            const bool ok = member.is_array() && member.size() == 2 && member[0].is_number_integer() &&
                            member[1].is_number_integer() && member[0] >= 1 && member[1] >= 1 &&
                            member[0] <= max_image_side && member[1] <= max_image_side;
            if (!ok)
                return fail("size: expected [width, height], integers from 1 to " + std::to_string(max_image_side) +
                            ", got " + describe(member));
            job.size = {member[0].get<int>(), member[1].get<int>()};
        } else if (key == "camera") {
            if (!member.is_object()) return fail("camera: expected an object of camera keys, got " + describe(member));
            job.camera = member;
        } else if (key == "samples") {
            if (!member.is_number_integer() || !(member >= 1 && member <= max_samples) ||
                !valid_sample_count(member.get<int>()))
                return fail("samples: expected 1, 2, 4, 8 or 16, got " + describe(member));
            job.samples = member.get<int>();
        } else {
            return fail("unknown key \"" + key +
                        "\" (expected scene or view, output, depth, normal, object_id, triangle_id, size, samples, "
                        "camera, azimuth, elevation)");
        }
    }
    if (job.scene.empty() == job.view.empty())
        return fail(job.scene.empty() ? "scene: missing; expected the path of a scene file (or view: a model file)"
                                      : "view: expected either scene or view, not both");
    if (!job.view.empty() && !job.camera.empty())
        return fail("camera: not with view, whose camera frames the model (set azimuth and elevation)");
    if (job.view.empty() && (job.azimuth_deg || job.elevation_deg))
        return fail(std::string(job.azimuth_deg ? "azimuth" : "elevation") + ": only with view, not with scene");
    if (job.output.empty()) return fail("output: missing; expected a relative .png path");
    return job;
}

}  // namespace

std::vector<Job> parse_jobs(std::string_view text, const fs::path& folder, const fs::path& out) {
    std::vector<Job> jobs;
    std::map<fs::path, std::size_t> first_line_of_output;
    std::size_t line = 0;
    for (std::size_t begin = 0; begin < text.size();) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view content(text.data() + begin, end - begin);
        begin = end + 1;
        ++line;
        if (content.find_first_not_of(" \t\r") == std::string_view::npos) continue;
        Job job;
        job.line = line;
        try {
            job = read_job(parse_line(content), line, folder, out);
        } catch (const BadLine& e) {
            job.error = e.message;
        }
        // Every file a job writes is written by it alone.
        for (const auto& [key, path] : {std::pair{"output", &job.output},
                                        {"depth", &job.depth},
                                        {"normal", &job.normal},
                                        {"object_id", &job.object_id},
                                        {"triangle_id", &job.triangle_id}}) {
            if (!job.error.empty() || path->empty()) continue;
            const auto [it, first] = first_line_of_output.emplace(*path, line);
            if (!first)
                job.error = std::string(key) + ": " + path->string() + " is already an output of line " +
                            std::to_string(it->second);
        }
        jobs.push_back(std::move(job));
    }
    return jobs;
}

}  // namespace raster::scene
