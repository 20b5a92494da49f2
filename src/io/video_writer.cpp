#include "io/video_writer.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "base/input_error.h"
#include "io/atomic_file.h"

extern char** environ;

namespace crowdsynth {
namespace {

constexpr size_t kStderrTailBytes = 4096;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_executable(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::filesystem::path find_program(const std::string& name) {
  if (name.empty()) return {};
  if (name.find('/') != std::string::npos)
    return is_executable(name) ? std::filesystem::absolute(name) : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  size_t start = 0;
  for (;;) {
    const size_t end = dirs.find(':', start);
    std::string dir =
        dirs.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (is_executable(candidate)) return std::filesystem::absolute(candidate);
    if (end == std::string::npos) return {};
    start = end + 1;
  }
}

std::string video_container(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".mp4") return "mp4";
  if (ext == ".mov") return "mov";
  if (ext == ".mkv") return "matroska";
  if (ext == ".webm") return "webm";
  throw InputError("video file " + path.string() + ": unsupported extension '" +
                   path.extension().string() + "' (use .mp4, .mov, .mkv or .webm)");
}

namespace {

// ffmpeg's command line: raw RGBA frames of s's size and rate on stdin, encoded for `container`
// (VP9 for webm, H.264 otherwise) into `tmp`.
std::vector<std::string> ffmpeg_arguments(const std::filesystem::path& ffmpeg, const VideoSettings& s,
                                          const std::string& container, const std::filesystem::path& tmp) {
  char size[32], rate[32], crf[16];
  std::snprintf(size, sizeof(size), "%dx%d", s.width, s.height);
  std::snprintf(rate, sizeof(rate), "%.9g", s.fps);
  std::snprintf(crf, sizeof(crf), "%d", s.crf);
  std::vector<std::string> args = {ffmpeg.string(),
                                   "-hide_banner",
                                   "-nostats",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgba",
                                   "-s",
                                   size,
                                   "-framerate",
                                   rate,
                                   "-i",
                                   "pipe:0",
                                   "-an"};
  if (container == "webm") {
    // VP9 for the web, constant quality (its crf scale is not x264's: 32 looks like x264's 20).
    char vp9_crf[16];
    std::snprintf(vp9_crf, sizeof(vp9_crf), "%d", s.crf + 12);
    args.insert(args.end(), {"-c:v", "libvpx-vp9", "-crf", vp9_crf, "-b:v", "0", "-row-mt", "1", "-deadline",
                             "good", "-cpu-used", "4"});
  } else {
    args.insert(args.end(), {"-c:v", "libx264", "-crf", crf});
  }
  // BT.709 (what players assume for HD video), limited range, converted and tagged as such
  // (ffmpeg's default conversion is BT.601 and leaves the stream untagged).
  args.insert(args.end(), {"-vf", "scale=out_color_matrix=bt709:out_range=tv", "-pix_fmt", "yuv420p", "-colorspace",
                           "bt709", "-color_primaries", "bt709", "-color_trc", "bt709", "-color_range", "tv"});
  if (container == "mp4" || container == "mov") args.insert(args.end(), {"-movflags", "+faststart"});
  args.insert(args.end(), {"-f", container, tmp.string()});
  return args;
}

// Starts args[0] with args in its own process group, stdin and stderr on new pipes (their write
// and read ends returned in input_fd and stderr_fd), stdout on /dev/null; returns its pid.
// std::runtime_error where a pipe or the process cannot be made (nothing is left open then).
pid_t spawn_with_pipes(std::vector<std::string>& args, int& input_fd, int& stderr_fd) {
  pid_t pid = -1;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int in[2], err[2];
  if (::pipe2(in, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(in[0]);
    ::close(in[1]);
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, err[1], 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Its own process group: Ctrl-C in the terminal reaches crowdsynth only, which then decides
  // what happens to the video (render: abandon it). Default signal handling and mask for ffmpeg.
  sigset_t defaults, empty;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigemptyset(&empty);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &empty);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  const int rc = ::posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(in[0]);
  ::close(err[1]);
  if (rc != 0) {
    ::close(in[1]);
    ::close(err[0]);
    throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  }
  input_fd = in[1];
  stderr_fd = err[0];
  return pid;
}

}  // namespace

VideoWriter::VideoWriter(std::filesystem::path path, const VideoSettings& s, int max_queued)
    : path_(std::move(path)), max_queued_(size_t(std::max(1, max_queued))) {
  if (s.width <= 0 || s.height <= 0 || s.width % 2 || s.height % 2)
    throw InputError("video size must be even in both dimensions for H.264 yuv420p, not " +
                     std::to_string(s.width) + "x" + std::to_string(s.height));
  if (!(s.fps > 0.0)) throw InputError("video frame rate must be positive");
  const std::string container = video_container(path_);
  check_replaceable_output(path_);
  const std::filesystem::path ffmpeg = find_program(s.ffmpeg);
  if (ffmpeg.empty())
    throw std::runtime_error(
        "cannot write " + path_.string() + ": '" + s.ffmpeg +
        "' not found on PATH (install ffmpeg, e.g. with tools/setup, or render a PNG sequence "
        "without --video)");
  frame_bytes_ = size_t(s.width) * size_t(s.height) * 4;
  tmp_ = path_;
  tmp_ += ".tmp";
  {
    // A run killed outright (SIGKILL) leaves its temporary: the next run removes it first (ffmpeg
    // would overwrite it, but a run that fails before ffmpeg finishes would otherwise keep it).
    std::error_code ec;
    if (std::filesystem::is_regular_file(tmp_, ec)) std::filesystem::remove(tmp_, ec);
  }

  std::vector<std::string> args = ffmpeg_arguments(ffmpeg, s, container, tmp_);
  pid_ = spawn_with_pipes(args, input_fd_, stderr_fd_);
  writer_ = std::thread([this] { writer_loop(); });
  stderr_reader_ = std::thread([this] { stderr_loop(); });
}

VideoWriter::~VideoWriter() {
  abandon();
}

void VideoWriter::writer_loop() {
  // A write to a pipe whose reader exited raises SIGPIPE in the writing thread: blocked here, the
  // write fails with EPIPE instead and the error is reported like any other.
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
  for (;;) {
    std::vector<uint8_t> frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
      writing_ = true;
    }
    space_ready_.notify_all();
    const auto t0 = std::chrono::steady_clock::now();
    size_t done = 0;
    int error = 0;
    while (done < frame.size()) {
      const ssize_t n = ::write(input_fd_, frame.data() + done, frame.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error = n < 0 ? errno : EIO;
        break;
      }
      done += size_t(n);
    }
    if (error == EPIPE) {  // consume the pending SIGPIPE of this thread
      const timespec zero{0, 0};
      sigtimedwait(&pipe_signal, nullptr, &zero);
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      writing_ = false;
      busy_seconds_ += dt;
      if (error && !error_)
        error_ = std::make_exception_ptr(std::runtime_error(
            std::string("ffmpeg stopped reading frames (") + std::strerror(error) + ")"));
      if (!error) ++written_;
      if (error) queue_.clear();
    }
    idle_.notify_all();
    space_ready_.notify_all();
    if (error) return;
  }
}

void VideoWriter::stderr_loop() {
  char buffer[1024];
  for (;;) {
    const ssize_t n = ::read(stderr_fd_, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    std::lock_guard<std::mutex> lock(mutex_);
    stderr_tail_.append(buffer, size_t(n));
    if (stderr_tail_.size() > kStderrTailBytes)
      stderr_tail_.erase(0, stderr_tail_.size() - kStderrTailBytes);
  }
}

std::string VideoWriter::error_output() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return trim(stderr_tail_);
}

void VideoWriter::submit(std::vector<uint8_t> rgba) {
  if (done_) throw std::logic_error("VideoWriter::submit after finish");
  if (rgba.size() != frame_bytes_)
    throw std::invalid_argument("VideoWriter::submit: frame size does not match");
  {
    std::unique_lock<std::mutex> lock(mutex_);
    space_ready_.wait(lock, [&] { return queue_.size() < max_queued_ || error_; });
    if (!error_) {
      queue_.push_back(std::move(rgba));
      work_ready_.notify_one();
      return;
    }
  }
  finish();  // reports ffmpeg's exit status and error output
}

void VideoWriter::close_input() noexcept {
  if (input_fd_ >= 0) ::close(input_fd_);
  input_fd_ = -1;
}

void VideoWriter::stop_threads() noexcept {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  if (writer_.joinable()) writer_.join();
  close_input();  // ffmpeg sees the end of its input
}

void VideoWriter::finish() {
  if (done_) return;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [&] { return (queue_.empty() && !writing_) || error_; });
  }
  stop_threads();
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (stderr_reader_.joinable()) stderr_reader_.join();
  ::close(stderr_fd_);
  stderr_fd_ = -1;
  done_ = true;
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::string failure;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_) {
      try {
        std::rethrow_exception(error_);
      } catch (const std::exception& e) {
        failure = e.what();
      }
    }
  }
  if (!ok || !failure.empty()) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    std::string what = "cannot write " + path_.string() + ": ";
    if (WIFEXITED(status))
      what += "ffmpeg failed (exit code " + std::to_string(WEXITSTATUS(status)) + ")";
    else if (WIFSIGNALED(status))
      what += "ffmpeg was killed by signal " + std::to_string(WTERMSIG(status));
    if (!failure.empty()) what += (ok ? "" : "; ") + failure;
    const std::string out = error_output();
    if (!out.empty()) what += ":\n" + out;
    throw std::runtime_error(what);
  }
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) {
    std::filesystem::remove(tmp_, ec);
    throw std::runtime_error("cannot rename " + tmp_.string() + " to " + path_.string() + ": " +
                             ec.message());
  }
}

void VideoWriter::abandon() noexcept {
  if (done_) return;
  done_ = true;
  if (pid_ > 0) ::kill(pid_, SIGKILL);  // unblocks a writer stuck in write() (EPIPE)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
  }
  stop_threads();
  if (pid_ > 0)
    while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
    }
  pid_ = -1;
  if (stderr_reader_.joinable()) stderr_reader_.join();
  if (stderr_fd_ >= 0) ::close(stderr_fd_);
  stderr_fd_ = -1;
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

int64_t VideoWriter::frames_written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

double VideoWriter::busy_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_seconds_;
}

}  // namespace crowdsynth
