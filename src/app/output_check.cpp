#include "app/output_check.h"

#include <unistd.h>

#include "base/input_error.h"
#include "io/atomic_file.h"

namespace crowdsynth {

void check_output_file(const std::filesystem::path& out, std::string_view flag) {
  const std::string f(flag);
  const std::filesystem::path dir =
      out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir))
    throw InputError(f + ": cannot write " + out.string() + ": " + dir.string() +
                     " is not an existing folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(f + ": cannot write " + out.string() + ": " + dir.string() +
                     " is not writable");
  if (std::filesystem::is_directory(out))
    throw InputError(f + ": " + out.string() + " is a folder");
  check_replaceable_output(out, flag);
}

}  // namespace crowdsynth
