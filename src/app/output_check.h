#pragma once
// Checks on an output file path given on the command line, made before any long work.
#include <filesystem>

namespace crowdsynth {

// The file's folder must exist and be writable, and the path must not be a folder. Throws
// InputError "--out: cannot write <path>: <folder> is not an existing folder" (or "is not
// writable", "--out: <path> is a folder").
void check_output_file(const std::filesystem::path& out);

}  // namespace crowdsynth
