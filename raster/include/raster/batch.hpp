// Batch rendering (docs/batch.md): many images in one process from a JOBS
// file, one JSON object per line, sharded across processes by rank, and
// resumable (a job whose output exists is skipped). `raster batch` and the
// Python package's raster.batch run this.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "raster/error.hpp"
#include "raster/export.hpp"
#include "raster/renderer.hpp"

namespace raster {

// This process's share of a batch: job i (0-based, counting every non-blank
// line of the JOBS file) belongs to rank i mod world_size.
struct Shard {
    int rank = 0;
    int world_size = 1;
};

// The shard the environment gives, if any: Slurm job arrays
// (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT) or
// a Kubernetes Indexed Job (JOB_COMPLETION_INDEX, with `world_size` given,
// as Kubernetes does not say how many completions there are). Throws
// raster::Error on a malformed or inconsistent value.
RASTER_API std::optional<Shard> shard_from_environment(std::optional<int> world_size = std::nullopt);

struct BatchOptions {
    std::filesystem::path jobs;  // the JOBS file; paths in a job resolve relative to its folder
    std::filesystem::path out;   // where outputs go (a job's "output" is relative to it); created if missing
    Shard shard;
    bool force = false;       // redraw jobs whose outputs exist
    RendererConfig renderer;  // its samples are each job's scene's render.samples instead
};

enum class JobStatus : std::uint8_t { done, skipped, failed };

// What became of one job of this shard.
struct JobReport {
    std::size_t line = 0;  // 1-based line of the JOBS file
    JobStatus status = JobStatus::done;
    std::filesystem::path output;  // resolved; empty if the line named none
    std::string error;             // failed: "JOBS:line: reason"
};

struct BatchSummary {
    std::size_t jobs = 0;  // this shard's jobs
    std::size_t done = 0, skipped = 0, failed = 0;
    double seconds = 0.0;  // wall time of the whole batch
};

// Called after each of this shard's jobs, with the totals so far.
using BatchProgress = std::function<void(const JobReport& job, const BatchSummary& so_far)>;

// Runs this shard's jobs in file order. A job's error is reported (through
// `progress` and in the summary) and the batch goes on; only an unreadable
// JOBS file or output folder throws (raster::InputError / raster::Error).
RASTER_API BatchSummary run_batch(const BatchOptions& options, const BatchProgress& progress = {});

}  // namespace raster
