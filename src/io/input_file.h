#pragma once
// Reading an input file whole: every loader (scene, model, BVH, glTF, character, joint map,
// learner config, viewer script, state) opens its file through here, so a FIFO, a device, a
// folder or an oversized file is refused with one line before anything is read (a FIFO used to
// block forever, /dev/zero to read until memory ran out).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace crowdsynth {

// Checks that `path` is a regular file of at most `max_bytes` (InputError "<path>: ..." naming
// what it is otherwise: not found, a folder, a FIFO, a device, too large). `what` names the kind of
// file in the messages ("scene file", "model file").
uintmax_t check_input_file(const std::filesystem::path& path, const std::string& what,
                           uintmax_t max_bytes);

// check_input_file, then the whole file, read until its end (not to the size stat reports, which
// is 0 for /proc files), at most max_bytes (InputError when reading fails or there is more).
std::string read_input_text(const std::filesystem::path& path, const std::string& what,
                            uintmax_t max_bytes);
std::vector<uint8_t> read_input_bytes(const std::filesystem::path& path, const std::string& what,
                                      uintmax_t max_bytes);

}  // namespace crowdsynth
