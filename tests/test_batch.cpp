// run_batch (raster/batch.hpp): each job's image equals the same scene drawn
// alone; bad lines fail alone with their line and reason; shards partition
// the jobs; a rerun skips what exists; the environment gives the shard.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <stb/stb_image.h>

#include "raster/batch.hpp"
#include "raster/buffer_io.hpp"
#include "raster/scene.hpp"
#include "raster/view.hpp"
#include "temporary_folder.hpp"

namespace fs = std::filesystem;
using raster::test::TemporaryFolder;

namespace {

const fs::path source_dir = RASTER_SOURCE_DIR;

// The pixels of a PNG, RGBA.
std::vector<unsigned char> read_png(const fs::path& file, int& width, int& height) {
    int channels = 0;
    unsigned char* pixels = stbi_load(file.c_str(), &width, &height, &channels, 4);
    REQUIRE_MESSAGE(pixels != nullptr, "cannot read " << file);
    std::vector<unsigned char> out(pixels, pixels + std::size_t(width) * height * 4);
    stbi_image_free(pixels);
    return out;
}

std::vector<unsigned char> render_alone(raster::Scene scene) {
    raster::Renderer renderer(scene.image.width, scene.image.height, {.threads = 1, .samples = scene.samples});
    raster::draw_scene(renderer, scene);
    const auto* bytes = reinterpret_cast<const unsigned char*>(renderer.framebuffer().color());
    return {bytes, bytes + std::size_t(scene.image.width) * scene.image.height * 4};
}

// A JOBS file in `folder` naming tests/scenes by absolute path.
fs::path write_jobs(const fs::path& folder, const std::vector<std::string>& lines) {
    const fs::path jobs = folder / "jobs.jsonl";
    std::ofstream out(jobs);
    for (const std::string& line : lines) out << line << '\n';
    return jobs;
}

std::string scene_path(const char* name) { return (source_dir / "tests/scenes" / name).string(); }

// One thread: every job's image is the same whatever the count.
raster::BatchOptions options_for(const fs::path& jobs, const fs::path& out, raster::Shard shard = {}) {
    raster::BatchOptions options;
    options.jobs = jobs;
    options.out = out;
    options.shard = shard;
    options.renderer.threads = 1;
    return options;
}

struct Run {
    raster::BatchSummary summary;
    std::map<std::size_t, raster::JobReport> reports;  // by line
};

Run run(const raster::BatchOptions& options) {
    Run result;
    result.summary = raster::run_batch(
        options, [&](const raster::JobReport& job, const raster::BatchSummary&) { result.reports[job.line] = job; });
    return result;
}

}  // namespace

TEST_SUITE("batch") {
    TEST_CASE("good jobs match their scenes drawn alone; bad ones fail alone and say why") {
        TemporaryFolder folder;
        const std::string flat = scene_path("flat_cube.json"), sphere = scene_path("sphere_phong.json");
        const fs::path jobs = write_jobs(
            folder.path, {
                             R"({"scene": ")" + flat + R"(", "output": "a/flat.png"})",
                             "",
                             R"({"scene": ")" + sphere + R"(", "output": "sphere.png", "size": [64, 48]})",
                             R"({"scene": ")" + flat + R"(", "output": "eye.png", "camera": {"eye": [0, 3, 3]}})",
                             R"({"scene": "missing.json", "output": "missing.png"})",
                             R"({"scene": ")" + flat + R"(", "output": "a/flat.png"})",
                             R"({"scene": ")" + flat + R"(", "output": "x.png", "colour": 1})",
                             R"({"scene": ")" + flat + R"(", "output": "y.png", "camera": {"eye": [0, 0]}})",
                             R"({"scene": ")" + flat + R"(", "output": "../escape.png"})",
                             "{not json",
                             R"({"scene": ")" + flat + R"(", "output": "z.png", "output": "w.png"})",
                             R"({"scene": ")" + flat + R"(", "output": "d.png", "camera": {"eye": [[[[[[[[1]]]]]]]]}})",
                         });
        const fs::path out = folder.path / "out";
        const Run first = run(options_for(jobs, out));
        CHECK(first.summary.jobs == 11);
        CHECK(first.summary.done == 3);
        CHECK(first.summary.failed == 8);
        CHECK(first.summary.skipped == 0);

        int w = 0, h = 0;
        CHECK(read_png(out / "a/flat.png", w, h) == render_alone(raster::load_scene(flat)));
        raster::Scene small = raster::load_scene(sphere);
        small.image.width = 64;
        small.image.height = 48;
        CHECK(read_png(out / "sphere.png", w, h) == render_alone(small));
        CHECK((w == 64 && h == 48));
        // The camera override replaces eye and keeps the scene's target and fov.
        raster::Scene moved = raster::load_scene(flat);
        moved.camera.eye = {0, 3, 3};
        CHECK(read_png(out / "eye.png", w, h) == render_alone(moved));

        const auto error_of = [&](std::size_t line) {
            REQUIRE(first.reports.count(line) == 1);
            CHECK(first.reports.at(line).status == raster::JobStatus::failed);
            return first.reports.at(line).error;
        };
        const std::string prefix = jobs.string() + ":";
        CHECK(error_of(5).find(prefix + "5: ") == 0);
        CHECK(error_of(5).find("missing.json: open: cannot read file") != std::string::npos);
        CHECK(error_of(6).find("output: ") != std::string::npos);
        CHECK(error_of(6).find("is already an output of line 1") != std::string::npos);
        CHECK(error_of(7).find("unknown key \"colour\"") != std::string::npos);
        CHECK(error_of(8).find("camera.eye") != std::string::npos);
        CHECK(error_of(9).find("inside the output folder") != std::string::npos);
        CHECK(error_of(10).find("malformed JSON") != std::string::npos);
        CHECK(error_of(11).find("duplicate key \"output\"") != std::string::npos);
        CHECK(error_of(12).find("at most 8 levels") != std::string::npos);
        CHECK_FALSE(fs::exists(folder.path / "escape.png"));

        // A rerun skips every job whose output exists and draws nothing twice.
        const auto written = fs::last_write_time(out / "a/flat.png");
        const Run again = run(options_for(jobs, out));
        CHECK(again.summary.skipped == 3);
        CHECK(again.summary.done == 0);
        CHECK(fs::last_write_time(out / "a/flat.png") == written);
        // --force redraws them.
        raster::BatchOptions force = options_for(jobs, out);
        force.force = true;
        CHECK(run(force).summary.done == 3);
    }

    TEST_CASE("a job's samples replace the scene's render.samples; bad counts fail alone") {
        TemporaryFolder folder;
        const std::string flat = scene_path("flat_cube.json");
        const fs::path jobs =
            write_jobs(folder.path, {
                                        R"({"scene": ")" + flat + R"(", "output": "one.png"})",
                                        R"({"scene": ")" + flat + R"(", "output": "four.png", "samples": 4})",
                                        R"({"scene": ")" + flat + R"(", "output": "three.png", "samples": 3})",
                                        R"({"scene": ")" + flat + R"(", "output": "text.png", "samples": "4"})",
                                    });
        const fs::path out = folder.path / "out";
        const Run result = run(options_for(jobs, out));
        CHECK(result.summary.done == 2);
        CHECK(result.summary.failed == 2);
        raster::Scene scene = raster::load_scene(flat);
        int w = 0, h = 0;
        CHECK(read_png(out / "one.png", w, h) == render_alone(scene));
        scene.samples = 4;
        CHECK(read_png(out / "four.png", w, h) == render_alone(scene));
        CHECK(result.reports.at(3).error.find("samples: expected 1, 2, 4, 8 or 16, got 3") != std::string::npos);
        CHECK(result.reports.at(4).error.find("samples: expected 1, 2, 4, 8 or 16, got \"4\"") != std::string::npos);
    }

    TEST_CASE("view jobs draw what view_scene frames at their angles and size; misuse fails alone") {
        TemporaryFolder folder;
        const std::string bunny = (source_dir / "demos/models/bunny.obj").string();
        const fs::path jobs =
            write_jobs(folder.path,
                       {
                           R"({"view": ")" + bunny + R"(", "output": "front.png", "azimuth": 0, "elevation": 0})",
                           R"({"view": ")" + bunny + R"(", "output": "side.png", "azimuth": -90, "size": [80, 60]})",
                           R"({"view": ")" + bunny + R"(", "output": "c.png", "camera": {"eye": [0, 3, 3]}})",
                           R"({"view": ")" + bunny + R"(", "scene": ")" + scene_path("flat_cube.json") +
                               R"(", "output": "d.png"})",
                           R"({"scene": ")" + scene_path("flat_cube.json") + R"(", "output": "e.png", "azimuth": 10})",
                           R"({"view": ")" + bunny + R"(", "output": "f.png", "elevation": 91})",
                           R"({"view": "missing.obj", "output": "g.png"})",
                       });
        const fs::path out = folder.path / "out";
        const Run result = run(options_for(jobs, out));
        CHECK(result.summary.done == 2);
        CHECK(result.summary.failed == 5);
        int w = 0, h = 0;
        CHECK(read_png(out / "front.png", w, h) ==
              render_alone(raster::view_scene(bunny, {.azimuth_deg = 0.0f, .elevation_deg = 0.0f})));
        CHECK(read_png(out / "side.png", w, h) ==
              render_alone(raster::view_scene(bunny, {.width = 80, .height = 60, .azimuth_deg = -90.0f})));
        CHECK((w == 80 && h == 60));
        const auto error_of = [&](std::size_t line) { return result.reports.at(line).error; };
        CHECK(error_of(3).find("camera: not with view") != std::string::npos);
        CHECK(error_of(4).find("either scene or view") != std::string::npos);
        CHECK(error_of(5).find("azimuth: only with view") != std::string::npos);
        CHECK(error_of(6).find("elevation: expected -90 to 90 degrees") != std::string::npos);
        CHECK(error_of(7).find("missing.obj: open: cannot read file") != std::string::npos);
    }

    TEST_CASE("depth jobs write the camera_depth map beside the image; its name is checked and unique") {
        TemporaryFolder folder;
        const std::string flat = scene_path("flat_cube.json");
        const fs::path jobs =
            write_jobs(folder.path, {
                                        R"({"scene": ")" + flat + R"(", "output": "a.png", "depth": "d/a.npy"})",
                                        R"({"scene": ")" + flat + R"(", "output": "b.png", "depth": "a.png"})",
                                        R"({"scene": ")" + flat + R"(", "output": "c.png", "depth": "c.jpg"})",
                                        R"({"scene": ")" + flat + R"(", "output": "e.png", "depth": "../e.npy"})",
                                    });
        const fs::path out = folder.path / "out";
        const Run result = run(options_for(jobs, out));
        CHECK(result.summary.done == 1);
        CHECK(result.summary.failed == 3);
        CHECK(result.reports.at(2).error.find("depth: ") != std::string::npos);
        CHECK(result.reports.at(2).error.find("is already an output of line 1") != std::string::npos);
        CHECK(result.reports.at(3).error.find("depth: expected a relative .npy, .exr or .png path") !=
              std::string::npos);
        CHECK(result.reports.at(4).error.find("inside the output folder") != std::string::npos);
        // The map is camera_depth of the scene drawn alone, as a .npy (128-byte header, float32).
        const raster::Scene scene = raster::load_scene(flat);
        raster::Renderer renderer(scene.image.width, scene.image.height, {.threads = 1});
        raster::draw_scene(renderer, scene);
        const std::vector<float> depth = raster::camera_depth(renderer.framebuffer(), scene.camera);
        std::ifstream in(out / "d/a.npy", std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        REQUIRE(bytes.size() == 128 + depth.size() * 4);
        CHECK(std::memcmp(bytes.data() + 128, depth.data(), depth.size() * 4) == 0);
        // A rerun skips the job; without its depth map it draws again.
        CHECK(run(options_for(jobs, out)).summary.skipped == 1);
        fs::remove(out / "d/a.npy");
        CHECK(run(options_for(jobs, out)).summary.done == 1);
        CHECK(fs::exists(out / "d/a.npy"));
    }

    TEST_CASE("normal, object_id and triangle_id jobs write the renderer's outputs; names checked and unique") {
        TemporaryFolder folder;
        const std::string flat = scene_path("flat_cube.json");
        const fs::path jobs = write_jobs(
            folder.path,
            {
                R"({"scene": ")" + flat +
                    R"(", "output": "a.png", "normal": "n/a.npy", "object_id": "i/a.npy", "triangle_id": "t/a.png"})",
                R"({"scene": ")" + flat + R"(", "output": "b.png", "normal": "b.png"})",
                R"({"scene": ")" + flat + R"(", "output": "c.png", "object_id": "c.exr"})",
                R"({"scene": ")" + flat + R"(", "output": "e.png", "triangle_id": "i/a.npy"})",
            });
        const fs::path out = folder.path / "out";
        const Run result = run(options_for(jobs, out));
        CHECK(result.summary.done == 1);
        CHECK(result.summary.failed == 3);
        CHECK(result.reports.at(2).error.find("normal: ") != std::string::npos);
        CHECK(result.reports.at(3).error.find("object_id: expected a relative .npy or .png path") != std::string::npos);
        CHECK(result.reports.at(4).error.find("is already an output of line 1") != std::string::npos);
        // The files hold the outputs of the scene drawn alone.
        const raster::Scene scene = raster::load_scene(flat);
        raster::Renderer renderer(scene.image.width, scene.image.height, {.threads = 1});
        raster::draw_scene(renderer, scene, true, {.normal = true, .object_id = true, .triangle_id = true});
        const raster::FrameOutputs& o = renderer.outputs();
        const auto read = [](const fs::path& file) {
            std::ifstream in(file, std::ios::binary);
            return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        };
        const std::string normal = read(out / "n/a.npy"), ids = read(out / "i/a.npy");
        REQUIRE(normal.size() == 128 + o.normal.size() * 4);
        CHECK(std::memcmp(normal.data() + 128, o.normal.data(), o.normal.size() * 4) == 0);
        REQUIRE(ids.size() == 128 + o.object_id.size() * 4);
        CHECK(std::memcmp(ids.data() + 128, o.object_id.data(), o.object_id.size() * 4) == 0);
        CHECK(std::count(o.object_id.begin(), o.object_id.end(), 1u) > 0);
        CHECK(fs::exists(out / "t/a.png"));
        // A rerun skips the job; without one of its files it draws again.
        CHECK(run(options_for(jobs, out)).summary.skipped == 1);
        fs::remove(out / "i/a.npy");
        CHECK(run(options_for(jobs, out)).summary.done == 1);
        CHECK(fs::exists(out / "i/a.npy"));
    }

    TEST_CASE("shards partition the jobs: job i belongs to rank i mod W") {
        TemporaryFolder folder;
        std::vector<std::string> lines;
        for (int i = 0; i < 7; ++i)
            lines.push_back(R"({"scene": ")" + scene_path("flat_cube.json") + R"(", "output": ")" + std::to_string(i) +
                            R"(.png", "size": [16, 16]})");
        lines.insert(lines.begin() + 3, "   ");  // blank lines are not jobs
        const fs::path jobs = write_jobs(folder.path, lines);
        std::set<std::string> seen;
        std::size_t total = 0;
        for (int rank = 0; rank < 3; ++rank) {
            const Run shard = run(options_for(jobs, folder.path / "out", {rank, 3}));
            total += shard.summary.done;
            CHECK(shard.summary.failed == 0);
            for (const auto& [line, report] : shard.reports) {
                const int job = std::stoi(report.output.stem().string());
                CHECK(job % 3 == rank);
                CHECK(seen.insert(report.output.filename().string()).second);
            }
        }
        CHECK(total == 7);
        CHECK(seen.size() == 7);
        CHECK_THROWS_AS(raster::run_batch(options_for(jobs, folder.path, {3, 3})), raster::Error);
    }

    TEST_CASE("the shard from Slurm's and Kubernetes' environment") {
        const auto clear = [] {
            for (const char* name :
                 {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "JOB_COMPLETION_INDEX"})
                ::unsetenv(name);
        };
        clear();
        CHECK_FALSE(raster::shard_from_environment().has_value());
        ::setenv("SLURM_ARRAY_TASK_ID", "5", 1);
        ::setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
        ::setenv("SLURM_ARRAY_TASK_MIN", "3", 1);
        const auto slurm = raster::shard_from_environment();
        REQUIRE(slurm.has_value());
        CHECK((slurm->rank == 2 && slurm->world_size == 4));
        ::setenv("SLURM_ARRAY_TASK_ID", "7", 1);
        CHECK_THROWS_AS(raster::shard_from_environment(), raster::Error);
        ::setenv("SLURM_ARRAY_TASK_ID", "x", 1);
        CHECK_THROWS_AS(raster::shard_from_environment(), raster::Error);
        clear();
        ::setenv("JOB_COMPLETION_INDEX", "2", 1);
        CHECK_THROWS_AS(raster::shard_from_environment(), raster::Error);  // needs the world size
        const auto indexed = raster::shard_from_environment(5);
        REQUIRE(indexed.has_value());
        CHECK((indexed->rank == 2 && indexed->world_size == 5));
        CHECK_THROWS_AS(raster::shard_from_environment(2), raster::Error);
        clear();
    }
}
