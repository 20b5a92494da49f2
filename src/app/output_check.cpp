#include "app/output_check.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "base/input_error.h"
#include "io/atomic_file.h"

namespace crowdsynth {

void check_folder_writable(const std::filesystem::path& folder, const std::string& failure) {
  std::error_code ec;
  std::filesystem::path dir =
      std::filesystem::absolute(folder.empty() ? std::filesystem::path(".") : folder, ec);
  if (ec) throw std::runtime_error(failure + ": " + ec.message());
  while (!std::filesystem::exists(dir, ec) && dir.has_parent_path() && dir.parent_path() != dir)
    dir = dir.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(failure + ": " + dir.string() + " is not a folder");
  std::string probe = (dir / ".crowdsynth-write-check-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) throw std::runtime_error(failure + ": " + dir.string() + ": " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

void check_output_file(const std::filesystem::path& out, std::string_view flag) {
  const std::string f(flag);
  const std::filesystem::path dir =
      out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir))
    throw InputError(f + ": cannot write " + out.string() + ": " + dir.string() +
                     " is not an existing folder");
  if (std::filesystem::is_directory(out))
    throw InputError(f + ": " + out.string() + " is a folder");
  check_replaceable_output(out, flag);
  check_folder_writable(dir, f + ": cannot write " + out.string());
}

}  // namespace crowdsynth
