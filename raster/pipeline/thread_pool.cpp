#include "pipeline/thread_pool.hpp"

#include <algorithm>
#include <utility>

namespace raster::pipeline {

namespace {

// Polls before a worker sleeps: 39 microseconds of pause instructions on
// the AMD Zen 5 we measured, up to ~100 on cores whose pause is slower
// (140 cycles on Intel Skylake).
constexpr int spin_polls = 2000;

void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
}

}  // namespace

ThreadPool::ThreadPool(int threads) : blocks_(std::make_unique<Block[]>(std::size_t(std::max(threads, 1)))) {
    threads_.reserve(std::size_t(threads > 1 ? threads - 1 : 0));
    for (int w = 1; w < threads; ++w) threads_.emplace_back([this, w] { worker_loop(w); });
}

ThreadPool::~ThreadPool() {
    try {
        wait();
    } catch (...) {  // an exception of a job nobody joined has no one to go to
    }
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
}

void ThreadPool::run(std::size_t count, void* fn, Invoke invoke) {
    wait();
    if (count == 0) return;
    // One item, or no workers: run inline, with no synchronization at all.
    if (threads_.empty() || count == 1) {
        for (std::size_t i = 0; i < count; ++i) invoke(fn, i, 0);
        return;
    }
    open(count, fn, invoke);
    finish();
}

void ThreadPool::open(std::size_t count, void* fn, Invoke invoke) {
    const std::lock_guard lock(mutex_);
    fn_ = fn;
    invoke_ = invoke;
    error_ = nullptr;
    const std::size_t n = std::size_t(size());
    for (std::size_t w = 0; w < n; ++w) {
        blocks_[w].next.store(count * w / n, std::memory_order_relaxed);
        blocks_[w].end = count * (w + 1) / n;
    }
    failed_.store(false, std::memory_order_relaxed);
    open_ = true;
    generation_.fetch_add(1, std::memory_order_release);
    if (sleeping_ > 0) wake_.notify_all();
}

void ThreadPool::finish() {
    work(0);
    // Every index is claimed; those a worker holds finish soon.
    for (int i = 0; i < spin_polls && joined_.load(std::memory_order_acquire) != 0; ++i) spin_pause();
    std::unique_lock lock(mutex_);
    open_ = false;
    idle_.wait(lock, [this] { return joined_ == 0; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

bool ThreadPool::claim(Block& block, std::size_t& index) {
    // The load first: a finished block is not written again by every thief.
    if (block.next.load(std::memory_order_relaxed) >= block.end) return false;
    index = block.next.fetch_add(1, std::memory_order_relaxed);
    return index < block.end;
}

void ThreadPool::work(int worker) {
    // Its own block, then each other block in turn until all are claimed; a
    // block once found empty stays empty, so one round suffices.
    const int n = size();
    int from = worker;
    while (!failed_.load(std::memory_order_relaxed)) {
        std::size_t i = 0;
        while (!claim(blocks_[std::size_t(from)], i)) {
            from = (from + 1) % n;
            if (from == worker) return;
        }
        try {
            invoke_(fn_, i, worker);
        } catch (...) {
            const std::lock_guard lock(mutex_);
            if (!error_) error_ = std::current_exception();
            failed_.store(true, std::memory_order_relaxed);
        }
    }
}

void ThreadPool::worker_loop(int worker) {
    std::uint64_t seen = 0;
    for (;;) {
        for (int i = 0; i < spin_polls && generation_.load(std::memory_order_acquire) == seen; ++i) spin_pause();
        std::unique_lock lock(mutex_);
        ++sleeping_;
        wake_.wait(lock, [&] { return stop_ || generation_.load(std::memory_order_relaxed) != seen; });
        --sleeping_;
        if (stop_) return;
        seen = generation_.load(std::memory_order_relaxed);
        if (!open_) continue;
        ++joined_;
        lock.unlock();
        work(worker);
        lock.lock();
        if (--joined_ == 0 && !open_) idle_.notify_one();
    }
}

}  // namespace raster::pipeline
