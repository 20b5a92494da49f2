#pragma once
// The PNG sequence folder of `render`: frame_NNNNN.png files and render.json, the settings that
// decide the frames' bytes (so `render --resume` continues only a sequence made the same way).
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

namespace crowdsynth {

// <dir>/frame_NNNNN.png (five digits at least).
std::filesystem::path frame_path(const std::filesystem::path& dir, int64_t index);

// Removes every frame_NNNNN.png and frame_NNNNN.png.tmp in `dir`; other files are left alone.
// Returns how many were removed.
int remove_frames(const std::filesystem::path& dir);
// Removes only the frame_NNNNN.png.tmp files a killed run left.
int remove_partial_frames(const std::filesystem::path& dir);
// The lowest index in [0, frames) without a frame file, or `frames` when all are there.
int64_t first_missing_frame(const std::filesystem::path& dir, int64_t frames);

// Settings as name -> value text, compared field by field.
using RenderSettings = std::map<std::string, std::string>;

// FNV-1a (64 bit) of a file's bytes as 16 hex digits (a changed scene or model file is a
// different input). Throws InputError when the file cannot be read.
std::string file_fingerprint(const std::filesystem::path& path);

// Writes <dir>/<name> (render.json; a frame range's render_A_B.json) atomically. Throws
// std::runtime_error on I/O failure.
void write_render_manifest(const std::filesystem::path& dir, const RenderSettings& settings,
                           const std::string& name = "render.json");
// Throws InputError when <dir>/<name> is missing or unreadable, or when a setting differs
// (the message names the setting and both values).
void check_render_manifest(const std::filesystem::path& dir, const RenderSettings& settings,
                           const std::string& name = "render.json");

}  // namespace crowdsynth
