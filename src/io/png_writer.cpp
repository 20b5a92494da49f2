#include "io/png_writer.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <stb_image.h>
#include <stb_image_write.h>

namespace crowdsynth {
namespace {

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<uint8_t>*>(context);
  const auto* bytes = static_cast<const uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

std::mutex& stb_level_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

std::vector<uint8_t> encode_png(std::span<const uint8_t> rgba, int width, int height, int level) {
  if (width <= 0 || height <= 0 || rgba.size() < size_t(width) * size_t(height) * 4)
    throw std::runtime_error("encode_png: image size does not match the pixel data");
  std::vector<uint8_t> out;
  out.reserve(size_t(width) * height);
  int ok;
  {
    // stb keeps the zlib level in a global; it is read at the start of each encode. Encodes at
    // the same level (the only use here) can share it, so the lock only guards the write.
    std::lock_guard<std::mutex> lock(stb_level_mutex());
    stbi_write_png_compression_level = level;
  }
  ok = stbi_write_png_to_func(&append_bytes, &out, width, height, 4, rgba.data(), width * 4);
  if (!ok) throw std::runtime_error("PNG encoding failed");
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
