// Batch rendering (raster/batch.hpp, docs/batch.md): the JOBS file read
// whole up front (batch_jobs.hpp), so that every shard numbers the jobs and
// finds duplicate outputs alike; then this shard's jobs in order, each scene
// parsed once and kept (a view's model loaded once), and one renderer
// reused while the image size stays the same.
#include "raster/batch.hpp"

#include <charconv>
#include <chrono>
#include <cstdlib>
#include <list>
#include <string_view>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "raster/buffer_io.hpp"
#include "raster/framebuffer.hpp"
#include "raster/image_io.hpp"
#include "raster/scene.hpp"
#include "raster/view.hpp"
#include "scene/batch_jobs.hpp"
#include "scene/text_file.hpp"

namespace raster {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Parsed scenes kept for reuse: enough for jobs that cycle through a few
// scenes, bounded for a JOBS file where every job names its own.
constexpr std::size_t scene_cache_size = 16;

// A scene as loaded, and its JSON, into which a job's camera and size are
// merged and checked by the scene reader itself; or a view's model as
// view_scene loads it (no JSON: frame_view places its camera).
struct CachedScene {
    fs::path path;
    bool view = false;
    json document;
    Scene scene;
};

class SceneCache {
public:
    const CachedScene& get(const fs::path& path, bool view) {
        for (auto it = entries_.begin(); it != entries_.end(); ++it) {
            if (it->path == path && it->view == view) {
                entries_.splice(entries_.begin(), entries_, it);
                return entries_.front();
            }
        }
        CachedScene entry{path, view, json(), Scene()};
        if (view) {
            entry.scene = view_scene(path);
        } else {
            const std::string text = scene::read_text_file(path, max_scene_file_bytes);
            entry.document = json::parse(text, nullptr, false);
            entry.scene = parse_scene(text, path);
        }
        entries_.push_front(std::move(entry));
        if (entries_.size() > scene_cache_size) entries_.pop_back();
        return entries_.front();
    }

private:
    std::list<CachedScene> entries_;  // most recently used first
};

// The scene of `job`: the cached one, or a copy with the job's camera keys
// and size. Those are checked by parsing the scene's own JSON with the keys
// merged in (a key set to null removes the scene's) and its materials and
// objects replaced by one primitive, so that the checks and messages are the scene reader's
// and no mesh is read again.
Scene scene_for_view_or_camera(const scene::Job& job, const CachedScene& cached) {
    if (cached.view) {
        ViewOptions view;
        if (job.size) std::tie(view.width, view.height) = *job.size;
        view.azimuth_deg = job.azimuth_deg.value_or(view.azimuth_deg);
        view.elevation_deg = job.elevation_deg.value_or(view.elevation_deg);
        Scene scene = cached.scene;
        frame_view(scene, view);
        return scene;
    }
    if (job.camera.empty() && !job.size) return cached.scene;
    json document = cached.document;
    for (const auto& [key, value] : job.camera.items()) {
        if (value.is_null()) document["camera"].erase(key);
        else document["camera"][key] = value;
    }
    if (job.size) {
        document["image"]["width"] = job.size->first;
        document["image"]["height"] = job.size->second;
    }
    document["materials"] = {{"checked", json::object()}};
    document["objects"] = json::array({{{"mesh", {{"cube", {{"size", 1}}}}}, {"material", "checked"}}});
    Scene checked;
    try {
        checked = parse_scene(document.dump(), job.scene);
    } catch (const InputError& e) {
        throw Error("with the job's camera and size, " + std::string(e.what()));
    }
    Scene scene = cached.scene;
    scene.image = checked.image;
    scene.camera = checked.camera;
    return scene;
}

// The job's scene with its size, camera and samples.
Scene scene_for(const scene::Job& job, const CachedScene& cached) {
    Scene scene = scene_for_view_or_camera(job, cached);
    if (job.samples) scene.samples = *job.samples;
    return scene;
}

std::optional<int> environment_int(const char* name) {
    const char* text = std::getenv(name);
    if (!text) return std::nullopt;
    int value = 0;
    const std::string_view view(text);
    const auto [end, error] = std::from_chars(view.data(), view.data() + view.size(), value);
    if (error != std::errc() || end != view.data() + view.size() || value < 0)
        throw Error(std::string(name) + ": expected a non-negative integer, got \"" + text + "\"");
    return value;
}

}  // namespace

std::optional<Shard> shard_from_environment(std::optional<int> world_size) {
    if (const auto task = environment_int("SLURM_ARRAY_TASK_ID")) {
        const auto count = environment_int("SLURM_ARRAY_TASK_COUNT");
        if (!count || *count < 1) throw Error("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
        const int first = environment_int("SLURM_ARRAY_TASK_MIN").value_or(0);
        const Shard shard{*task - first, world_size.value_or(*count)};
        if (shard.rank < 0 || shard.rank >= shard.world_size)
            throw Error("SLURM_ARRAY_TASK_ID " + std::to_string(*task) + " is not one of " +
                        std::to_string(shard.world_size) + " tasks from SLURM_ARRAY_TASK_MIN " + std::to_string(first));
        return shard;
    }
    if (const auto index = environment_int("JOB_COMPLETION_INDEX")) {
        if (!world_size) throw Error("JOB_COMPLETION_INDEX is set: give the number of completions as --world-size");
        if (*index >= *world_size)
            throw Error("JOB_COMPLETION_INDEX " + std::to_string(*index) + " is not below the world size " +
                        std::to_string(*world_size));
        return Shard{*index, *world_size};
    }
    return std::nullopt;
}

BatchSummary run_batch(const BatchOptions& options, const BatchProgress& progress) {
    if (options.shard.world_size < 1 || options.shard.rank < 0 || options.shard.rank >= options.shard.world_size)
        throw Error("run_batch: rank " + std::to_string(options.shard.rank) + " of world size " +
                    std::to_string(options.shard.world_size) + ": expected 0 <= rank < world size");
    const auto start = std::chrono::steady_clock::now();
    const std::vector<scene::Job> jobs = scene::parse_jobs(
        scene::read_text_file(options.jobs, scene::max_jobs_file_bytes), options.jobs.parent_path(), options.out);
    std::error_code error;
    fs::create_directories(options.out, error);
    if (error || !fs::is_directory(options.out))
        throw Error(options.out.string() +
                    ": cannot create the output folder: " + (error ? error.message() : "not a folder"));

    const auto rank = std::size_t(options.shard.rank), world_size = std::size_t(options.shard.world_size);
    BatchSummary summary;
    summary.jobs = jobs.size() > rank ? (jobs.size() - rank + world_size - 1) / world_size : 0;
    SceneCache scenes;
    std::optional<Renderer> renderer;
    const std::string jobs_name = options.jobs.string();
    for (std::size_t i = rank; i < jobs.size(); i += world_size) {
        const scene::Job& job = jobs[i];
        JobReport report;
        report.line = job.line;
        report.output = job.output;
        try {
            if (!job.error.empty()) throw Error(job.error);
            const auto written = [](const fs::path& file) { return file.empty() || fs::exists(file); };
            if (!options.force && fs::exists(job.output) && written(job.depth) && written(job.normal) &&
                written(job.object_id) && written(job.triangle_id)) {
                report.status = JobStatus::skipped;
            } else {
                const bool view = !job.view.empty();
                const Scene scene = scene_for(job, scenes.get(view ? job.view : job.scene, view));
                // The scene's render.samples sizes the renderer, as its image does.
                RendererConfig config = options.renderer;
                config.samples = scene.samples;
                if (!renderer || renderer->framebuffer().width() != scene.image.width ||
                    renderer->framebuffer().height() != scene.image.height || renderer->samples() != scene.samples) {
                    renderer.reset();  // free the old one's memory before the new one takes its own
                    renderer.emplace(scene.image.width, scene.image.height, config);
                }
                const OutputRequest outputs{.depth = !job.depth.empty(),
                                            .normal = !job.normal.empty(),
                                            .object_id = !job.object_id.empty(),
                                            .triangle_id = !job.triangle_id.empty()};
                // Only a depth map needs the frame's depth written back.
                draw_scene(*renderer, scene, outputs.depth, outputs);
                const Framebuffer& framebuffer = renderer->framebuffer();
                const FrameOutputs& buffers = renderer->outputs();
                const int width = framebuffer.width(), height = framebuffer.height();
                fs::create_directories(job.output.parent_path());
                // RGBA for a transparent background, as `raster render` writes it.
                write_png(framebuffer, job.output, {.alpha = scene.image.background_alpha < 1.0f});
                if (outputs.depth) {
                    fs::create_directories(job.depth.parent_path());
                    write_depth(job.depth,
                                {camera_depth({buffers.depth, width, height, 1}, scene.camera), width, height, 1});
                }
                if (outputs.normal) {
                    fs::create_directories(job.normal.parent_path());
                    write_normals(job.normal, {buffers.normal, width, height, 3});
                }
                if (outputs.object_id) {
                    fs::create_directories(job.object_id.parent_path());
                    write_ids(job.object_id, {buffers.object_id, width, height, 1});
                }
                if (outputs.triangle_id) {
                    fs::create_directories(job.triangle_id.parent_path());
                    write_ids(job.triangle_id, {buffers.triangle_id, width, height, 1}, 1);
                }
            }
        } catch (const std::exception& e) {
            report.status = JobStatus::failed;
            report.error = jobs_name + ":" + std::to_string(job.line) + ": " + e.what();
        }
        switch (report.status) {
            case JobStatus::done: ++summary.done; break;
            case JobStatus::skipped: ++summary.skipped; break;
            case JobStatus::failed: ++summary.failed; break;
        }
        summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (progress) progress(report, summary);
    }
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
}

}  // namespace raster
