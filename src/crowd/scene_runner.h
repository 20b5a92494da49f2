#pragma once
// A scene on the CPU animation, with its metrics: the glue `crowdsynth simulate` and
// `render --scene` use, and the tests run scenes through.
#include <memory>
#include <vector>

#include "anim/crowd_animation.h"
#include "anim/synergy_model.h"
#include "crowd/crowd_metrics.h"
#include "crowd/crowd_setup.h"
#include "crowd/crowd_simulation.h"
#include "crowd/scene.h"

namespace crowdsynth {

class SceneRunner {
 public:
  // Keeps references to scene and model (they must outlive the runner). measure = false skips
  // the metrics (rendering). Throws InputError for a scene the model cannot run (no LUT).
  SceneRunner(const Scene& scene, const SynergyModel& model, bool measure = true, SimulationOptions options = {});

  // One simulation step (scene.dt), observed by the metrics.
  void step();
  // Steps until time() >= seconds.
  void run_until(double seconds);
  MetricsReport report(int lambda2_iterations = 300) const;

  const CrowdSimulation& simulation() const { return *sim_; }
  CrowdSimulation& simulation() { return *sim_; }
  const CpuCrowdAnimation& animation() const { return *anim_; }
  const CrowdSetup& setup() const { return setup_; }
  const std::vector<glm::mat4>& inverse_bind() const { return inverse_bind_; }

 private:
  const Scene& scene_;
  const SynergyModel& model_;
  CrowdSetup setup_;
  std::vector<glm::mat4> inverse_bind_;
  std::unique_ptr<CpuCrowdAnimation> anim_;
  std::unique_ptr<CrowdSimulation> sim_;
  std::unique_ptr<CrowdMetrics> metrics_;
  std::vector<uint8_t> angle_dofs_;
};

// The model's style names, in model order (what parse_scene resolves styles against).
std::vector<std::string> style_names(const SynergyModel& model);

}  // namespace crowdsynth
