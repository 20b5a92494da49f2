#pragma once
// A scene on the CPU animation, with its metrics: the glue `crowdsynth simulate` and
// `render --scene` use, and the tests run scenes through.
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "anim/crowd_animation.h"
#include "anim/synergy_model.h"
#include "crowd/crowd_ground_metrics.h"
#include "crowd/crowd_metrics.h"
#include "crowd/crowd_setup.h"
#include "crowd/crowd_simulation.h"
#include "crowd/scene.h"

namespace crowdsynth {

// Makes the animation a scene runs on (the GPU one lives in crowdsynth_gpu): from the setup's
// controls, blends and phases and the mesh's inverse bind matrices. Returns the animation and the
// feedback lag it has (SimulationOptions::feedback_lag).
using AnimationFactory = std::function<std::unique_ptr<CrowdAnimation>(
    const CrowdSetup& setup, std::span<const glm::mat4> inverse_bind)>;

class SceneRunner {
 public:
  // Keeps references to scene and model (they must outlive the runner). measure = false skips
  // the metrics (rendering). Throws InputError for a scene the model cannot run (no LUT).
  // Without a factory the scene runs on CpuCrowdAnimation with the groups' bodies
  // (make_scene_bodies: characters and sizes); with one, on what it makes, with
  // options.feedback_lag as the caller sets it (1 for the GPU animation). The joint-jerk metric
  // needs the CPU animation's DOFs and is not measured otherwise.
  SceneRunner(const Scene& scene, const SynergyModel& model, bool measure = true, SimulationOptions options = {},
              const AnimationFactory& factory = {});

  // One simulation step (scene.dt), observed by the metrics.
  void step();
  // Steps until time() >= seconds.
  void run_until(double seconds);
  MetricsReport report(int lambda2_iterations = 300) const;

  const CrowdSimulation& simulation() const { return *sim_; }
  CrowdSimulation& simulation() { return *sim_; }
  const CrowdAnimation& animation() const { return *anim_; }
  CrowdAnimation& animation() { return *anim_; }
  // The CPU animation, or null when the scene runs on another one.
  const CpuCrowdAnimation* cpu_animation() const { return cpu_; }
  const CrowdSetup& setup() const { return setup_; }
  const std::vector<glm::mat4>& inverse_bind() const { return inverse_bind_; }

 private:
  CrowdSetup setup_;
  std::vector<glm::mat4> inverse_bind_;
  std::unique_ptr<CrowdAnimation> anim_;
  const CpuCrowdAnimation* cpu_ = nullptr;
  std::unique_ptr<CrowdSimulation> sim_;
  std::unique_ptr<CrowdMetrics> metrics_;
  std::unique_ptr<CrowdGroundMetrics> ground_;  // CPU animation only
  std::vector<uint8_t> angle_dofs_;
};

// The model's style names, in model order (what parse_scene resolves styles against).
std::vector<std::string> style_names(const SynergyModel& model);

}  // namespace crowdsynth
