#pragma once
// Atomic file output: write to "<path>.tmp", then rename, so a reader (or a killed run) never
// sees half a file.
#include <cstdint>
#include <filesystem>
#include <span>

namespace crowdsynth {

// Throws std::runtime_error naming the path when the folder is missing, unwritable or full; the
// temporary file is removed on failure.
void write_file_atomic(const std::filesystem::path& path, std::span<const uint8_t> bytes);

}  // namespace crowdsynth
