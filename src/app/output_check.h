#pragma once
// Checks on an output file path given on the command line, made before any long work.
#include <filesystem>
#include <string_view>

namespace crowdsynth {

// The file's folder must exist and be writable, the path must not be a folder, nor a link or
// special file (check_replaceable_output). Throws InputError "<flag>: cannot write <path>:
// <folder> is not an existing folder" (or "is not writable", "<flag>: <path> is a folder", ...).
void check_output_file(const std::filesystem::path& out, std::string_view flag = "--out");

}  // namespace crowdsynth
