#pragma once
// Checks on an output file path given on the command line, made before any long work.
#include <filesystem>
#include <string>
#include <string_view>

namespace crowdsynth {

// The file's folder must exist, the path must not be a folder, nor a link or special file
// (check_replaceable_output), and a file must be creatable in the folder (check_folder_writable).
// Throws InputError "<flag>: cannot write <path>: <folder> is not an existing folder" (or
// "<flag>: <path> is a folder", ...), exit 2; an unwritable folder is std::runtime_error, exit 1.
void check_output_file(const std::filesystem::path& out, std::string_view flag = "--out");

// Creates and removes a uniquely named empty file in `folder` or, for a folder still to be made,
// in its nearest existing ancestor: a read-only mount, missing permission or a file system that
// takes no new files (/proc) is found before any long work, also for root, to whom access(2) says
// every folder is writable. Throws std::runtime_error "<failure>: <the system's reason>" (exit 1,
// the README's unwritable disk); an existing ancestor that is no folder is InputError
// "<failure>: <path> is not a folder".
void check_folder_writable(const std::filesystem::path& folder, const std::string& failure);

}  // namespace crowdsynth
