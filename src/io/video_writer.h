#pragma once
// Video output through an ffmpeg child process: RGBA8 frames are streamed to its stdin over a
// pipe (no image files), ffmpeg encodes H.264 (libx264, yuv420p) into "<path>.tmp", and the file
// is renamed to <path> only once ffmpeg exited successfully, so a failed or interrupted run
// leaves no half-written video. Frames are written on a worker thread (bounded queue) so the
// encoder overlaps rendering.
#include <sys/types.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace crowdsynth {

// The absolute path of an executable called `name` on $PATH (or `name` itself when it contains a
// slash and is executable); empty when there is none.
std::filesystem::path find_program(const std::string& name);

struct VideoSettings {
  int width = 0, height = 0;  // even: yuv420p halves the chroma resolution
  double fps = 30.0;          // frames per second written into the stream
  // x264 constant rate factor: 18 is "visually lossless or nearly so" (x264/ffmpeg H.264
  // encoding guide, trac.ffmpeg.org/wiki/Encode/H.264); lower is larger and better.
  int crf = 18;
  std::string ffmpeg = "ffmpeg";  // program name (looked up on $PATH) or path
};

// The ffmpeg container name (-f) for an output path: .mp4, .mov, .mkv (H.264) or .webm (VP9); throws InputError for
// any other extension.
std::string video_container(const std::filesystem::path& path);

class VideoWriter {
 public:
  // Starts ffmpeg writing `path`.tmp. Throws InputError for odd sizes, a non-positive fps or an
  // unknown extension, std::runtime_error when ffmpeg is not found or cannot be started.
  VideoWriter(std::filesystem::path path, const VideoSettings& settings, int max_queued = 3);
  // Without finish(): abandon().
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Queues one frame (width * height * 4 bytes, rows top to bottom). Blocks while max_queued
  // frames wait. Rethrows the first write error (e.g. ffmpeg died; the message carries the end
  // of its error output).
  void submit(std::vector<uint8_t> rgba);
  // Writes the queued frames, closes the pipe, waits for ffmpeg and renames the file into place.
  // Throws std::runtime_error (with ffmpeg's error output) when ffmpeg failed; the temporary file
  // is removed then.
  void finish();
  // Stops ffmpeg and removes the temporary file (interrupted runs). Never throws.
  void abandon() noexcept;

  int64_t frames_written() const;
  // Seconds the worker spent blocked in write() to ffmpeg (encoder back-pressure; benchmarks).
  double busy_seconds() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  void writer_loop();
  void stderr_loop();
  void close_input() noexcept;
  void stop_threads() noexcept;
  std::string error_output() const;

  std::filesystem::path path_, tmp_;
  size_t frame_bytes_ = 0;
  size_t max_queued_ = 3;
  pid_t pid_ = -1;
  int input_fd_ = -1;   // ffmpeg's stdin (write end)
  int stderr_fd_ = -1;  // ffmpeg's stderr (read end)
  mutable std::mutex mutex_;
  std::condition_variable work_ready_, space_ready_, idle_;
  std::deque<std::vector<uint8_t>> queue_;
  bool writing_ = false, stopping_ = false, done_ = false;
  int64_t written_ = 0;
  double busy_seconds_ = 0.0;
  std::exception_ptr error_;
  std::string stderr_tail_;  // the last few KB of ffmpeg's error output
  std::thread writer_, stderr_reader_;
};

}  // namespace crowdsynth
