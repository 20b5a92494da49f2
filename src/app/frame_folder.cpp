#include "app/frame_folder.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <regex>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/input_error.h"
#include "io/atomic_file.h"
#include "io/input_file.h"

namespace crowdsynth {
namespace {

constexpr int kManifestVersion = 1;

int remove_matching(const std::filesystem::path& dir, const std::regex& pattern) {
  int removed = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && std::regex_match(e.path().filename().string(), pattern)) {
      std::filesystem::remove(e.path());
      ++removed;
    }
  }
  return removed;
}

}  // namespace

std::filesystem::path frame_path(const std::filesystem::path& dir, int64_t index) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%05lld.png", static_cast<long long>(index));
  return dir / name;
}

int remove_frames(const std::filesystem::path& dir) {
  static const std::regex pattern(R"(frame_\d{5,}\.png(\.tmp)?)");
  return remove_matching(dir, pattern);
}

int remove_partial_frames(const std::filesystem::path& dir) {
  static const std::regex pattern(R"(frame_\d{5,}\.png\.tmp)");
  return remove_matching(dir, pattern);
}

int64_t first_missing_frame(const std::filesystem::path& dir, int64_t frames) {
  std::error_code ec;
  for (int64_t i = 0; i < frames; ++i)
    if (!std::filesystem::is_regular_file(frame_path(dir, i), ec)) return i;
  return frames;
}

std::string file_fingerprint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path.string());
  uint64_t h = 1469598103934665603ull;  // FNV-1a offset basis and prime (64 bit)
  char buffer[65536];
  while (in) {
    in.read(buffer, sizeof(buffer));
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buffer[i]);
      h *= 1099511628211ull;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

void write_render_manifest(const std::filesystem::path& dir, const RenderSettings& settings, const std::string& name) {
  nlohmann::json j;
  j["crowdsynth_render"] = kManifestVersion;
  j["settings"] = settings;
  const std::string text = j.dump(2) + "\n";
  write_file_atomic(
      dir / name,
      std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

void check_render_manifest(const std::filesystem::path& dir, const RenderSettings& settings, const std::string& name) {
  const std::filesystem::path file = dir / name;
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(file, ec)))
    throw InputError(
        "cannot resume: " + file.string() +
        " not found (the folder holds no render started by this version of crowdsynth)");
  // Read like every input: a FIFO or a device in its place is refused, not read (1 MiB: a
  // manifest is a few hundred bytes).
  std::string text;
  try {
    text = read_input_text(file, "render manifest", uintmax_t{1} << 20);
  } catch (const InputError& e) {
    throw InputError(std::string("cannot resume: ") + e.what());
  }
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object() || !j.contains("settings") || !j["settings"].is_object())
    throw InputError("cannot resume: " + file.string() + " is not a render manifest");
  if (!j.contains("crowdsynth_render") || j["crowdsynth_render"] != kManifestVersion)
    throw InputError("cannot resume: " + file.string() + " has an unsupported manifest version");
  const nlohmann::json& stored = j["settings"];
  for (const auto& [name, value] : settings) {
    const std::string before = stored.contains(name) && stored[name].is_string()
                                   ? stored[name].get<std::string>()
                                   : std::string("(not set)");
    if (before != value)
      throw InputError("cannot resume: " + dir.string() + " was rendered with " + name + " = " +
                       before + ", this run has " + value);
  }
  for (const auto& [name, value] : stored.items())
    if (!settings.count(name))
      throw InputError("cannot resume: " + dir.string() + " was rendered with " + name +
                       ", which this run does not set");
}

}  // namespace crowdsynth
