// Raw DEFLATE (RFC 1951) for the PNG writer (png.cpp), internal: a byte
// stream fed in pieces (a filtered row at a time) is coded as dynamic-Huffman
// blocks whose only matches are runs, distance 1, as zlib's Z_RLE strategy
// codes them. Up-filtered renders are mostly runs of zeros and small
// differences; coding only those, without zlib's general machinery (a
// sliding window, per-byte bookkeeping for the other strategies), is what
// makes this several times faster than zlib's deflate at the same sizes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

namespace raster::io {

// Huffman code lengths, at most `limit` bits, for the symbols' frequencies
// (zero: the symbol gets no code). If only one symbol occurs, it and one
// other get a length of 1, so that the code is complete, which inflate
// requires of the code-length code (RFC 1951 3.2.7; zlib's inflate_table).
// frequencies.size() == lengths.size() <= 320, and the sum of the
// frequencies below 2^32; 2^limit must cover the number of symbols.
void huffman_lengths(std::span<const std::uint32_t> frequencies, int limit, std::span<std::uint8_t> lengths);

class RleDeflater {
public:
    // Tokens (literals and runs) buffered per block: one dynamic block each,
    // like zlib's 16K-symbol buffer at its default memLevel 8.
    static constexpr std::size_t block_tokens = 16 * 1024;

    RleDeflater();  // throws std::bad_alloc

    // Appends `data` to the stream. A run never reaches back before the
    // first byte written (each part of a PNG starts with an empty window).
    void write(std::span<const unsigned char> data);

    // Codes what is buffered and ends the stream on a byte boundary: with the
    // final block (BFINAL=1) if `final`, else with an empty stored block, as
    // zlib's Z_SYNC_FLUSH does, so that another raw stream's blocks can
    // follow. Nothing may be written afterwards.
    void finish(bool final);

    // The compressed bytes since the last clear_output(), whole bytes only
    // (the bits of a byte not yet complete stay pending).
    std::span<const unsigned char> output() const { return {out_.get(), size_}; }
    // Forgets what output() returned. Taking the output in pieces keeps the
    // buffer small and its memory warm: on the VMs we measure on a page
    // fault costs about 13 us, as much as coding 20 KB.
    void clear_output() { size_ = 0; }

private:
    void tokenize(const unsigned char* data, std::size_t size);
    void write_block(bool final);
    void reserve(std::size_t bytes);

    // Token t < 256 is the literal byte t; t >= 256 a run of t - 253 copies
    // (3..258) of the byte before it.
    std::unique_ptr<std::uint16_t[]> tokens_;
    std::size_t token_count_ = 0;
    int previous_ = -1;  // the last byte written, -1 before any

    // The output: whole bytes in out_, the last < 8 bits pending in bits_.
    // Memory: the 32 KiB of tokens and the output, whose capacity stays
    // within twice what it holds between clear_output() calls plus one
    // block's worst case (about 43 KiB, reserved but mostly not touched).
    std::unique_ptr<unsigned char[]> out_;
    std::size_t size_ = 0, capacity_ = 0;
    std::uint64_t bits_ = 0;
    int bit_count_ = 0;
};

}  // namespace raster::io
