#include "io/input_file.h"

#include <fstream>
#include <system_error>

#include "base/input_error.h"

namespace crowdsynth {
namespace {

std::string kind_of(const std::filesystem::file_status& s) {
  switch (s.type()) {
    case std::filesystem::file_type::directory:
      return "a folder";
    case std::filesystem::file_type::fifo:
      return "a FIFO (named pipe)";
    case std::filesystem::file_type::character:
      return "a character device";
    case std::filesystem::file_type::block:
      return "a block device";
    case std::filesystem::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

// Reads by reading, up to max_bytes, not by the size stat reports: /proc files report 0 bytes
// (/proc/self/status was "empty file") and a file may grow while it is read.
template <class Buffer>
Buffer read_whole(const std::filesystem::path& path, const std::string& what, uintmax_t max_bytes) {
  const uintmax_t size = check_input_file(path, what, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the " + what);
  Buffer out;
  out.reserve(static_cast<size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof(chunk)) || in.gcount() > 0) {
    const auto got = static_cast<size_t>(in.gcount());
    if (out.size() + got > max_bytes)
      throw InputError(path.string() + ": the " + what + " has more than the " +
                       std::to_string(max_bytes) + " bytes allowed");
    out.insert(out.end(), chunk, chunk + got);
  }
  if (in.bad()) throw InputError(path.string() + ": cannot read the " + what);
  return out;
}

}  // namespace

uintmax_t check_input_file(const std::filesystem::path& path, const std::string& what,
                           uintmax_t max_bytes) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw InputError(path.string() + ": the " + what + " does not exist");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path.string() + ": the " + what + " is " + kind_of(status) +
                     ", not a regular file");
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec)
    throw InputError(path.string() + ": cannot read the " + what + "'s size (" + ec.message() +
                     ")");
  if (size > max_bytes)
    throw InputError(path.string() + ": the " + what + " has " + std::to_string(size) +
                     " bytes, more than the " + std::to_string(max_bytes) + " allowed");
  return size;
}

std::string read_input_text(const std::filesystem::path& path, const std::string& what,
                            uintmax_t max_bytes) {
  return read_whole<std::string>(path, what, max_bytes);
}

std::vector<uint8_t> read_input_bytes(const std::filesystem::path& path, const std::string& what,
                                      uintmax_t max_bytes) {
  return read_whole<std::vector<uint8_t>>(path, what, max_bytes);
}

}  // namespace crowdsynth
