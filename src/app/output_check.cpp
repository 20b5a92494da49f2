#include "app/output_check.h"

#include <unistd.h>

#include "io/input_error.h"

namespace crowdsynth {

void check_output_file(const std::filesystem::path& out) {
  const std::filesystem::path dir =
      out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir))
    throw InputError("--out: cannot write " + out.string() + ": " + dir.string() +
                     " is not an existing folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError("--out: cannot write " + out.string() + ": " + dir.string() +
                     " is not writable");
  if (std::filesystem::is_directory(out))
    throw InputError("--out: " + out.string() + " is a folder");
}

}  // namespace crowdsynth
