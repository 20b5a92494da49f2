#include "io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "base/input_error.h"

namespace crowdsynth {

void check_replaceable_output(const std::filesystem::path& path, std::string_view flag) {
  const std::string prefix = flag.empty() ? std::string() : std::string(flag) + ": ";
  if (path == "-")
    throw InputError(prefix + "-: writing to standard output is not supported; give a file name (./- for a file named -)");
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::symlink_status(path, ec);
  if (ec || !std::filesystem::exists(st) || std::filesystem::is_regular_file(st)) return;
  const char* what = std::filesystem::is_symlink(st)          ? "a symbolic link"
                     : std::filesystem::is_fifo(st)           ? "a FIFO (named pipe)"
                     : std::filesystem::is_character_file(st) ? "a character device"
                     : std::filesystem::is_block_file(st)     ? "a block device"
                     : std::filesystem::is_socket(st)         ? "a socket"
                     : std::filesystem::is_directory(st)      ? "a folder"
                                                              : "not a regular file";
  throw InputError(prefix + path.string() + ": is " + std::string(what) +
                   ": outputs are replaced through a temporary file, so it is not replaced; give the path of a plain file");
}

void write_file_atomic(const std::filesystem::path& path, std::span<const uint8_t> bytes) {
  check_replaceable_output(path);
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(errno));
  size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
  int flush_error = std::fflush(f);
  int saved_errno = errno;
  int close_error = std::fclose(f);
  if (n != bytes.size() || flush_error != 0 || close_error != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path.string() + ": " +
                             std::strerror(saved_errno ? saved_errno : EIO));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
  }
}

}  // namespace crowdsynth
