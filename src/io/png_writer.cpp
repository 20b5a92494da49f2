#include "io/png_writer.h"

#include <cerrno>
#include <csetjmp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <string>
#include <stdexcept>

#include <png.h>
#include <stb_image.h>

namespace crowdsynth {
namespace {

void append_bytes(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + size);
}

void flush_nothing(png_structp) {}

void png_warn(png_structp, png_const_charp) {}

}  // namespace

// libpng with the SUB filter and zlib's default strategy: at level 1-3 this is ~5x faster than
// stb_image_write's encoder on 1280x720 frames (measured with crowdsynth bench) for files ~10 %
// larger; PNG decoding (tests) still uses stb_image.
std::vector<uint8_t> encode_png(std::span<const uint8_t> rgba, int width, int height, int level) {
  if (width <= 0 || height <= 0 || rgba.size() < size_t(width) * size_t(height) * 4)
    throw std::runtime_error("encode_png: image size does not match the pixel data");
  std::vector<uint8_t> out;
  out.reserve(size_t(width) * height);
  // libpng reports errors by longjmp to the setjmp below (no C++ exception crosses its C code;
  // only trivially destructible locals are created after the setjmp).
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, &png_warn);
  if (!png) throw std::runtime_error("PNG encoding failed: out of memory");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("PNG encoding failed: out of memory");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("PNG encoding failed");
  }
  {
    png_set_write_fn(png, &out, &append_bytes, &flush_nothing);
    png_set_compression_level(png, std::clamp(level, 0, 9));
    png_set_filter(png, PNG_FILTER_TYPE_BASE, level <= 3 ? PNG_FILTER_SUB : PNG_ALL_FILTERS);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y)
      png_write_row(png, const_cast<png_bytep>(rgba.data() + size_t(y) * width * 4));
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(&png, &info);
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
