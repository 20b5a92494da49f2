#include "crowd/scene_runner.h"

#include "anim/humanoid_mesh.h"
#include "base/input_error.h"
#include "crowd/scene_bodies.h"

namespace crowdsynth {

std::vector<std::string> style_names(const SynergyModel& model) {
  std::vector<std::string> names;
  for (const SynergyStyle& s : model.styles) names.push_back(s.name);
  return names;
}

SceneRunner::SceneRunner(const Scene& scene, const SynergyModel& model, bool measure, SimulationOptions options,
                         const AnimationFactory& factory) {
  if (model.lut.resolution == 0)
    throw InputError(scene.source + ": the model has no baked source maps (LUT); scenes need the oscillator drive");
  setup_ = make_crowd_setup(scene, model);
  const SkinnedMesh humanoid = make_humanoid_mesh(model.skeleton);
  inverse_bind_ = humanoid.inverse_bind;
  if (factory) {
    anim_ = factory(setup_, inverse_bind_);
  } else {
    // The groups' characters and sizes (their leg lengths set their stride and contacts).
    const SceneBodies bodies = make_scene_bodies(scene, model, humanoid);
    auto cpu = std::make_unique<CpuCrowdAnimation>(model, bodies.bodies, setup_.controls, setup_.blends, setup_.phase);
    cpu_ = cpu.get();
    anim_ = std::move(cpu);
    if (measure) ground_ = std::make_unique<CrowdGroundMetrics>(*cpu_, bodies.meshes, bodies.names, scene.dt);
  }
  sim_ = std::make_unique<CrowdSimulation>(scene, model, setup_, *anim_, options);
  if (measure) {
    metrics_ = std::make_unique<CrowdMetrics>(*sim_);
    for (const DofChannel& d : model.dofs)
      angle_dofs_.push_back(d.learned && (d.kind == DofKind::JointRotation || d.kind == DofKind::RootRotation));
  }
}

void SceneRunner::step() {
  sim_->step();
  if (metrics_) {
    metrics_->observe(*sim_);
    if (cpu_) metrics_->observe_dofs(cpu_->dofs(), angle_dofs_);
    if (ground_) ground_->observe(*cpu_);
  }
}

void SceneRunner::run_until(double seconds) {
  while (sim_->time() + 1e-9 < seconds) step();
}

MetricsReport SceneRunner::report(int lambda2_iterations) const {
  if (!metrics_) throw std::logic_error("scene runner was created without metrics");
  MetricsReport r = metrics_->report(*sim_, lambda2_iterations);
  if (ground_) r.ground = ground_->report();
  return r;
}

}  // namespace crowdsynth
