// The renderer's workers: a fixed set of threads created once with the
// renderer and joined when it is destroyed (no global pool, so distinct
// renderers share nothing). Every stage that runs in parallel is a
// parallel_for over independent work items; the calling thread takes part as
// worker 0, so a pool of one thread starts no thread at all.
//
// Scheduling is dynamic, from a static start: the indices are cut into one
// contiguous block per worker; each worker claims the indices of its own
// block in order, then helps the others finish theirs, so uneven items
// (tiles with many triangles, chunks that clip) balance themselves. Starting
// from blocks keeps an index on one core from job to job (chunk k's set-up
// list and bins are written by the same worker batch after batch) and
// neighbouring items together, which matters where a cache line takes long
// to move between cores (docs/threads.md has the figures). Results never
// depend on which worker ran an item: callers write each item's output into
// storage owned by the item, or into per-worker accumulators that are
// summed (integers, so in any order).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace raster::pipeline {

class ThreadPool {
public:
    // `threads` >= 1 workers in all, the caller included.
    explicit ThreadPool(int threads);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return int(threads_.size()) + 1; }

    // Calls fn(index, worker) once for every index in [0, count), with worker
    // in [0, size()) and no two calls at once on one worker, and returns when
    // all calls have returned. The first exception a call throws is rethrown
    // here (indices not yet started are skipped). Allocates nothing: `fn` is
    // referred to, not copied. Not reentrant: `fn` must not call
    // parallel_for on the same pool. A job start() began is finished first.
    template <class Fn>
    void parallel_for(std::size_t count, Fn&& fn) {
        using F = std::remove_reference_t<Fn>;
        run(count, const_cast<void*>(static_cast<const void*>(std::addressof(fn))),
            [](void* f, std::size_t index, int worker) { (*static_cast<F*>(f))(index, worker); });
    }

    // Starts fn(index, worker) for every index in [0, count) on the other
    // workers and returns at once, so that the caller can do serial work
    // meanwhile; the caller joins the job (claims what is left of it, then
    // waits for it) in wait() or in the next parallel_for or start(). `fn`
    // must stay alive and whatever it reads unchanged until then; its
    // exceptions are rethrown there. With no other worker it runs inline.
    template <class Fn>
    void start(std::size_t count, Fn& fn) {
        wait();
        if (count == 0) return;
        if (threads_.empty()) return parallel_for(count, fn);
        open(count, const_cast<void*>(static_cast<const void*>(std::addressof(fn))),
             [](void* f, std::size_t index, int worker) { (*static_cast<Fn*>(f))(index, worker); });
        started_ = true;
    }
    // Finishes the job start() began, if any.
    void wait() {
        if (started_) {
            started_ = false;
            finish();
        }
    }

private:
    using Invoke = void (*)(void* fn, std::size_t index, int worker);

    void run(std::size_t count, void* fn, Invoke invoke);
    void open(std::size_t count, void* fn, Invoke invoke);  // publishes a job
    void finish();                                          // takes part in it, then waits for it
    void work(int worker);                                  // claims indices of the current job until none are left
    void worker_loop(int worker);

    std::vector<std::thread> threads_;

    // The current job. Workers join it under mutex_ while it is open; the
    // caller closes it once every index is claimed and waits for the joined
    // workers to leave, so a worker that wakes late skips a finished job
    // instead of delaying it (which matters with more threads than cores).
    // Between jobs a worker first polls generation_ for a few microseconds:
    // a frame is dozens of back-to-back jobs, and waking a sleeping thread
    // costs tens of microseconds on a virtual machine. Only then it sleeps,
    // and the caller signals wake_ only if someone sleeps. The caller, done
    // with its share, likewise polls joined_ before it sleeps on idle_: a
    // small job (a draw of a few thousand triangles) ends microseconds after
    // the caller's last item, so a sleep and wake-up would cost more than
    // the job.
    std::mutex mutex_;
    std::condition_variable wake_;              // workers: a new job, or shutdown
    std::condition_variable idle_;              // caller: the last joined worker left
    std::atomic<std::uint64_t> generation_{0};  // written under mutex_
    bool open_ = false;
    bool stop_ = false;
    std::atomic<int> joined_{0};  // written under mutex_; the caller polls it
    int sleeping_ = 0;
    void* fn_ = nullptr;
    Invoke invoke_ = nullptr;
    std::exception_ptr error_;
    bool started_ = false;  // the open job is start()'s, not yet joined by the caller

    // Worker w's block of the current job: [next, end) is left to claim.
    // A cache line each, since the owner claims from it once per index.
    struct alignas(64) Block {
        std::atomic<std::size_t> next{0};
        std::size_t end = 0;
    };
    static bool claim(Block& block, std::size_t& index);
    std::unique_ptr<Block[]> blocks_;  // size() of them
    alignas(64) std::atomic<bool> failed_{false};
};

}  // namespace raster::pipeline
