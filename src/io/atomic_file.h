#pragma once
// Atomic file output: write to "<path>.tmp", then rename, so a reader (or a killed run) never
// sees half a file.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

namespace crowdsynth {

// Throws std::runtime_error naming the path when the folder is missing, unwritable or full; the
// temporary file is removed on failure; InputError as check_replaceable_output.
void write_file_atomic(const std::filesystem::path& path, std::span<const uint8_t> bytes);

// Every output is replaced through a temporary file, which would put a plain file in place of a
// symbolic link, a FIFO or a device (and a reader of a FIFO would get nothing). So an output path
// that exists and is not a regular file is refused (InputError "<path>: is a symbolic link ...:
// not replaced; give the path of a plain file"), and so is "-" (standard output is not written
// to; without this it would become a file named "-"). A non-empty `flag` ("--out") starts the
// message.
void check_replaceable_output(const std::filesystem::path& path, std::string_view flag = {});

}  // namespace crowdsynth
