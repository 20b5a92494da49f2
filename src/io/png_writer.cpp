#include "io/png_writer.h"

#include <cerrno>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <string>
#include <stdexcept>

#include <libdeflate.h>
#include <stb_image.h>

namespace crowdsynth {
namespace {

void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(uint8_t(v >> shift));
}

// One PNG chunk: length, type, data, CRC-32 of type and data.
void put_chunk(std::vector<uint8_t>& out, const char (&type)[5], std::span<const uint8_t> data) {
  put_u32(out, static_cast<uint32_t>(data.size()));
  const size_t at = out.size();
  out.resize(at + 4 + data.size());
  std::memcpy(out.data() + at, type, 4);
  if (!data.empty()) std::memcpy(out.data() + at + 4, data.data(), data.size());
  put_u32(out, libdeflate_crc32(0, out.data() + at, 4 + data.size()));
}

uint8_t paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return uint8_t(pa <= pb && pa <= pc ? a : (pb <= pc ? b : c));
}

// Row y filtered with PNG filter type `f` (0 none, 1 sub, 2 up, 3 average, 4 Paeth; 4 bytes per
// pixel) into out[0..stride), out[0] = f.
void filter_row(const uint8_t* row, const uint8_t* above, size_t stride, int f, uint8_t* out) {
  out[0] = uint8_t(f);
  for (size_t x = 0; x + 1 < stride; ++x) {
    const int a = x >= 4 ? row[x - 4] : 0, b = above ? above[x] : 0, c = above && x >= 4 ? above[x - 4] : 0;
    const int predictor = f == 0 ? 0 : f == 1 ? a : f == 2 ? b : f == 3 ? (a + b) / 2 : paeth(a, b, c);
    out[x + 1] = uint8_t(row[x] - predictor);
  }
}

}  // namespace

// The scanlines filtered (level <= 3: every row with SUB, the fast choice for rendered frames;
// above: per row the filter with the smallest sum of absolute residuals, libpng's heuristic) and
// deflated by libdeflate at `level` into one IDAT chunk. libdeflate at level 3 takes 24 ms for a
// 1280x720 stadium frame against zlib's (libpng's) 42 ms, and its output is 3 % smaller
// (docs/benchmarks.md); PNG decoding (tests) uses stb_image.
std::vector<uint8_t> encode_png(std::span<const uint8_t> rgba, int width, int height, int level) {
  if (width <= 0 || height <= 0 || rgba.size() < size_t(width) * size_t(height) * 4)
    throw std::runtime_error("encode_png: image size does not match the pixel data");
  const size_t row_bytes = size_t(width) * 4, stride = row_bytes + 1;
  std::vector<uint8_t> filtered(stride * size_t(height)), trial(level > 3 ? stride : 0);  // trial: the adaptive choice
  for (size_t y = 0; y < size_t(height); ++y) {
    const uint8_t* row = rgba.data() + y * row_bytes;
    const uint8_t* above = y > 0 ? row - row_bytes : nullptr;
    uint8_t* out = filtered.data() + y * stride;
    if (level <= 3) {
      filter_row(row, above, stride, 1, out);
      continue;
    }
    uint64_t best = UINT64_MAX;
    for (int f = 0; f < 5; ++f) {
      filter_row(row, above, stride, f, trial.data());
      uint64_t cost = 0;
      for (size_t x = 1; x < stride; ++x) cost += uint64_t(std::abs(int(int8_t(trial[x]))));
      if (cost < best) {
        best = cost;
        std::copy(trial.begin(), trial.end(), out);
      }
    }
  }
  libdeflate_compressor* compressor = libdeflate_alloc_compressor(std::clamp(level, 0, 9));
  if (!compressor) throw std::runtime_error("PNG encoding failed: out of memory");
  std::vector<uint8_t> idat(libdeflate_zlib_compress_bound(compressor, filtered.size()));
  const size_t packed =
      libdeflate_zlib_compress(compressor, filtered.data(), filtered.size(), idat.data(), idat.size());
  libdeflate_free_compressor(compressor);
  if (packed == 0) throw std::runtime_error("PNG encoding failed");
  idat.resize(packed);

  std::vector<uint8_t> out;
  out.reserve(packed + 64);
  for (int b : {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a}) out.push_back(uint8_t(b));  // \x89 P N G \r \n ^Z \n
  std::vector<uint8_t> header;
  put_u32(header, uint32_t(width));
  put_u32(header, uint32_t(height));
  for (int b : {8, 6, 0, 0, 0}) header.push_back(uint8_t(b));  // 8 bits, RGBA, deflate, adaptive filtering, no interlace
  put_chunk(out, "IHDR", header);
  put_chunk(out, "IDAT", idat);
  put_chunk(out, "IEND", {});
  return out;
}

void write_png(const std::filesystem::path& path, std::span<const uint8_t> rgba, int width,
               int height, int level) {
  std::vector<uint8_t> bytes = encode_png(rgba, width, height, level);
  write_file_atomic(path, bytes);
}

std::vector<uint8_t> read_png(const std::filesystem::path& path, int& width, int& height) {
  int channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &width, &height, &channels, 4);
  if (!data) throw std::runtime_error("cannot read PNG " + path.string() + ": " + stbi_failure_reason());
  std::vector<uint8_t> out(data, data + size_t(width) * height * 4);
  stbi_image_free(data);
  return out;
}

PngSequenceWriter::PngSequenceWriter(int width, int height, int level, int threads, int max_queued)
    : width_(width), height_(height), level_(level), max_queued_(size_t(std::max(1, max_queued))) {
  for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { worker(); });
}

PngSequenceWriter::~PngSequenceWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (auto& t : threads_) t.join();
}

void PngSequenceWriter::rethrow_if_failed() {
  if (error_) std::rethrow_exception(error_);
}

void PngSequenceWriter::submit(std::filesystem::path path, std::vector<uint8_t> rgba) {
  std::unique_lock<std::mutex> lock(mutex_);
  space_ready_.wait(lock, [&] { return queue_.size() < max_queued_ || error_; });
  rethrow_if_failed();
  queue_.push_back({std::move(path), std::move(rgba)});
  work_ready_.notify_one();
}

void PngSequenceWriter::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [&] { return (queue_.empty() && active_ == 0) || error_; });
  rethrow_if_failed();
}

int64_t PngSequenceWriter::frames_written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

double PngSequenceWriter::busy_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_seconds_;
}

void PngSequenceWriter::worker() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      job = std::move(queue_.front());
      queue_.pop_front();
      ++active_;
    }
    space_ready_.notify_one();
    auto t0 = std::chrono::steady_clock::now();
    std::exception_ptr failure;
    try {
      write_png(job.path, job.rgba, width_, height_, level_);
    } catch (...) {
      failure = std::current_exception();
    }
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --active_;
      busy_seconds_ += dt;
      if (failure && !error_) error_ = failure;
      if (!failure) ++written_;
    }
    idle_.notify_all();
    space_ready_.notify_all();
  }
}

}  // namespace crowdsynth
