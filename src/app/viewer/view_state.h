#pragma once
// `crowdsynth view --state-out FILE`: the viewer's final state as JSON, for tests and for
// reproducing a view: frames shown, simulation time, pause and time scale, the camera orbit, and
// per group its member count, centroid, the goal a click sent it to (null if none) and its base
// style blend. Written atomically.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "app/viewer/view_input.h"
#include "crowd/crowd_simulation.h"

namespace crowdsynth {

// The JSON text (numbers with 6 significant digits).
std::string view_state_json(const CrowdSimulation& sim, const std::vector<std::string>& styles,
                            const ViewControls& controls, int64_t frames);
// view_state_json written to `path` (temporary name, then rename; std::runtime_error on failure).
void write_view_state(const std::filesystem::path& path, const CrowdSimulation& sim,
                      const std::vector<std::string>& styles, const ViewControls& controls, int64_t frames);

}  // namespace crowdsynth
