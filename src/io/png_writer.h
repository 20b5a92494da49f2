#pragma once
// PNG output (scanline filters here, deflate by libdeflate): single images written atomically
// (temporary name, then rename), and a frame-sequence writer that encodes on worker threads so encoding overlaps
// rendering.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "io/atomic_file.h"

namespace crowdsynth {

// Encodes tightly packed RGBA8 rows as PNG at deflate level `level` (0..9, as zlib's: 0 stored,
// 1-3 fast with the SUB filter, 4-9 smaller with a filter chosen per row) and returns the bytes.
// Throws std::runtime_error on failure.
std::vector<uint8_t> encode_png(std::span<const uint8_t> rgba, int width, int height, int level);


// encode_png + write_file_atomic.
void write_png(const std::filesystem::path& path, std::span<const uint8_t> rgba, int width,
               int height, int level = 6);

// Reads a PNG into RGBA8 (for golden-image comparison). Throws std::runtime_error on failure.
std::vector<uint8_t> read_png(const std::filesystem::path& path, int& width, int& height);

// Encodes and writes frames on `threads` worker threads. submit() blocks while `max_queued`
// frames wait (bounded memory). The first error from a worker is rethrown by the next
// submit() or by finish().
class PngSequenceWriter {
 public:
  PngSequenceWriter(int width, int height, int level, int threads, int max_queued = 4);
  ~PngSequenceWriter();  // finishes outstanding work, swallowing errors (call finish() to see them)
  PngSequenceWriter(const PngSequenceWriter&) = delete;
  PngSequenceWriter& operator=(const PngSequenceWriter&) = delete;

  // Takes ownership of one frame (width * height * 4 bytes) to be written to `path`.
  void submit(std::filesystem::path path, std::vector<uint8_t> rgba);
  // Waits for every submitted frame; rethrows the first worker error.
  void finish();
  // Frames completely written so far.
  int64_t frames_written() const;
  // Total seconds workers spent encoding + writing (for benchmarks).
  double busy_seconds() const;

 private:
  struct Job {
    std::filesystem::path path;
    std::vector<uint8_t> rgba;
  };
  void worker();
  void rethrow_if_failed();

  int width_, height_, level_;
  size_t max_queued_;
  mutable std::mutex mutex_;
  std::condition_variable work_ready_, space_ready_, idle_;
  std::deque<Job> queue_;
  int active_ = 0;
  bool stopping_ = false;
  int64_t written_ = 0;
  double busy_seconds_ = 0.0;
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

}  // namespace crowdsynth
