// The set-up triangles of one chunk (batch.hpp), appended in submission
// order by one front-end worker and read by every back-end worker.
//
// With several threads a list is written with streaming (non-temporal)
// stores. Its memory was last read by the back end, so part of it sits in
// other cores' caches; an ordinary store must first take each line from
// them, and a streaming store writes the line without reading it. With one
// thread the lines are the writer's own, and ordinary stores keep them in
// cache for the back end. docs/threads.md ("The measurements behind the
// code's choices") has the figures.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <memory>
#include <span>
#include <utility>

#include "simd/baseline.hpp"
#include "pipeline/setup.hpp"

namespace raster::pipeline {

class SetupList {
public:
    explicit SetupList(bool streaming = false) : streaming_(streaming) {}

    // Reads as an array of size() triangles.
    std::size_t size() const { return size_; }
    std::size_t capacity() const { return capacity_; }
    const SetupTriangle* data() const { return data_; }
    const SetupTriangle& operator[](std::size_t i) const { return data_[i]; }
    std::span<const SetupTriangle> triangles() const { return {data_, size_}; }

    // Asks for triangle i's lines ahead of its use, non-temporally (the
    // back end reads each once; rasterize.inl).
    void prefetch(std::size_t i) const {
        const auto* t = reinterpret_cast<const char*>(data_ + i);
        for (std::size_t line = 0; line < sizeof(SetupTriangle); line += 64) __builtin_prefetch(t + line, 0, 0);
    }

    // Keeps the triangles; allocates only to grow.
    void reserve(std::size_t capacity) {
        if (capacity <= capacity_) return;
        auto grown = std::make_unique_for_overwrite<SetupTriangle[]>(capacity);
        if (size_ > 0) std::memcpy(grown.get(), data_, size_ * sizeof(SetupTriangle));
        owned_ = std::move(grown);
        data_ = owned_.get();
        capacity_ = capacity;
    }
    // An empty list in `storage` (room for `capacity`, outliving the list)
    // until it outgrows it.
    void use(SetupTriangle* storage, std::size_t capacity) {
        owned_.reset();
        data_ = storage;
        size_ = 0;
        capacity_ = capacity;
    }
    void clear() { size_ = 0; }

    // Where the next triangle is set up in place: the list's own next slot,
    // or with streaming stores a staging triangle they copy from. commit()
    // appends it; what is not committed is overwritten by the next one.
    // Inline, as push_back: it runs for every set-up triangle.
    SetupTriangle& staging() {
        if (streaming_) return staging_;
        if (size_ == capacity_) reserve(capacity_ * 2 + 16);
        return data_[size_];
    }
    void commit() {
        if (streaming_) push_back(staging_);
        else ++size_;
    }

    // Without streaming stores: room for `count` triangles at the end, set
    // up in place by a writer of several at a time (assemble.cpp's lanes);
    // append(n) keeps the first n of them.
    bool streaming() const { return streaming_; }
    SetupTriangle* room(std::size_t count) {
        if (size_ + count > capacity_) reserve(std::max(capacity_ * 2 + 16, size_ + count));
        return data_ + size_;
    }
    void append(std::size_t count) { size_ += count; }

    // Inline: it runs for every set-up triangle.
    void push_back(const SetupTriangle& t) {
        if (size_ == capacity_) reserve(capacity_ * 2 + 16);
        SetupTriangle& slot = data_[size_++];
        if (simd::baseline::streams && streaming_) {
            // Whole aligned lines (setup.hpp), 16 bytes a store.
            static_assert(sizeof t % 16 == 0 && alignof(SetupTriangle) % 16 == 0);
            simd::baseline::stream_copy(&slot, &t, sizeof t);
            return;
        }
        slot = t;
    }

    // Streaming stores are weakly ordered: a writer calls this before
    // another thread may read what it appended.
    void publish() const {
        if (streaming_) simd::baseline::stream_fence();
    }

private:
    SetupTriangle* data_ = nullptr;           // owned_, or use()'s storage
    std::unique_ptr<SetupTriangle[]> owned_;  // after growing
    std::size_t size_ = 0, capacity_ = 0;
    bool streaming_;
    SetupTriangle staging_;
};

}  // namespace raster::pipeline
