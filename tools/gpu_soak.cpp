// Soak of the GPU crowd animation (src/gpu/gpu_crowd_animation.h): a long run of a large coupled
// crowd through the three compute passes (oscillators over the CSR neighbour graph, LUT mixing,
// forward kinematics), checking after every block that every oscillator state, DOF and skin matrix
// read back from the device is finite, that the oscillator amplitudes stay bounded, and that the
// process's resident memory stays flat (the step allocates nothing). Prints a markdown table, one
// row per block, and exits 1 when a check fails. Not a test (minutes on lavapipe): run by hand.
// Usage: gpu_soak [--steps N] [--characters N] [--report-every N] [--model FILE] [--device NAME]
//   defaults: 20000 frame steps of 1/60 s (each one or more RK4 substeps), 10000 characters of the
//   default model in a grid of every style, a ring plus 3 random edges per character (mean degree
//   8) at the runtime's coupling gain, cadences +-5 % around each style's.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <malloc.h>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "anim/humanoid_mesh.h"
#include "anim/oscillator_network.h"
#include "anim/synergy_crowd.h"
#include "app/scene_run.h"
#include "gpu/gpu_crowd_animation.h"
#include "soak_common.h"
#include "vk/context.h"

using namespace crowdsynth;
using namespace crowdsynth::soak;

namespace {

bool finite_all(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

int run_soak(int argc, char** argv) {
  // Each block's snapshot allocates ~15 MB of host vectors and frees them again. glibc raises its
  // mmap threshold after the first such free, so later snapshots come from the heap and stay in
  // VmRSS (2.6 MiB growth over the first 8,000 steps of a 10,000-character run, flat afterwards):
  // a fixed threshold keeps them mmapped, so VmRSS measures the animation, not the allocator.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  check_args(argc, argv, "gpu_soak",
             "gpu_soak [--steps N] [--characters N] [--report-every N] [--model FILE] [--device NAME]: the GPU\n"
             "crowd animation of N characters, ring + 3 random edges each, read back and checked every block\n"
             "(docs/hardening.md)",
             {"--steps", "--characters", "--report-every", "--model", "--device"},
             {"--steps", "--characters", "--report-every"});
  const long steps = arg(argc, argv, "--steps", 20000);
  const int characters = static_cast<int>(arg(argc, argv, "--characters", 10000));
  const long every = std::max(1L, arg(argc, argv, "--report-every", std::max(1L, steps / 10)));
  if (steps < 1 || characters < 2) {
    std::fprintf(stderr, "gpu_soak: --steps must be >= 1 and --characters >= 2\n");
    return 2;
  }
  const SynergyModel model = load_model_or_default(arg_text(argc, argv, "--model", ""));
  vk::ContextOptions options;
  options.device_name = arg_text(argc, argv, "--device", "");
  vk::Context ctx(vk::options_from_environment(options));

  std::vector<int> styles;
  for (size_t s = 0; s < model.styles.size(); ++s) styles.push_back(static_cast<int>(s));
  CrowdStart start = crowd_start(model, synergy_grid(model, characters, styles, 7));
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<float> detune(0.95f, 1.05f);
  for (CharacterControl& c : start.controls) c.cadence_hz *= detune(rng);
  const SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  GpuCrowdAnimation anim(ctx, model, mesh.inverse_bind, start.controls, start.blends, start.phase);

  const std::vector<std::pair<int, int>> edges = ring_and_random_edges(characters, rng);
  const CouplingGraph graph = coupling_graph_from_edges(characters, edges);
  anim.set_coupling(&graph);

  // Amplitude and VmRSS bounds as tools/soak (soak_common.h), with the runtime's k.
  const double bound = amplitude_bound(model.oscillator);
  const double dt = 1.0 / 60.0;
  const double w_factor = 2.0 * std::acos(-1.0) * model.lut.period_factor;
  const int sources = static_cast<int>(model.sources);

  std::printf("# gpu_soak: %d characters x %d sources on %s, %ld steps of 1/60 s (%.0f s simulated), "
              "%zu coupling edges\n\n",
              characters, sources, ctx.info().name.c_str(), steps, steps * dt, edges.size());
  std::printf("| steps | RK4 substeps | simulated s | wall s | non-finite | max amplitude | order r (source 0) "
              "| VmRSS KiB |\n|---|---|---|---|---|---|---|---|\n");
  const auto t0 = std::chrono::steady_clock::now();
  Tally tally;
  for (long done = 0; done < steps;) {
    const long block = std::min(every, steps - done);
    for (long i = 0; i < block; ++i) anim.step(dt);
    done += block;
    anim.drain();
    const GpuCrowdAnimation::Snapshot s = anim.snapshot();
    long bad = 0;
    for (const std::vector<float>* v : {&s.y, &s.ydot, &s.dofs}) bad += finite_all(*v) ? 0 : 1;
    for (const gpu::SkinMatrix& m : s.skins)
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 4; ++k) bad += std::isfinite(m.rows[r][k]) ? 0 : 1;
    double amp_max = 0.0, re = 0.0, im = 0.0;
    for (int c = 0; c < characters; ++c) {
      const double w0 = w_factor * start.controls[c].cadence_hz;
      for (int j = 0; j < sources; ++j) {
        const double y = s.y[size_t(c) * sources + j], v = s.ydot[size_t(c) * sources + j];
        if (std::isfinite(y) && std::isfinite(v)) amp_max = std::max(amp_max, oscillator_amplitude(y, v, w0));
      }
      const double th = oscillator_phase(s.y[size_t(c) * sources], s.ydot[size_t(c) * sources], w0);
      re += std::cos(th);
      im += std::sin(th);
    }
    const long rss = resident_kib();
    tally.add_block(bad, amp_max, rss);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("| %ld | %lld | %.0f | %.1f | %ld | %.4f | %.4f | %ld |\n", done, static_cast<long long>(anim.substeps()),
                done * dt, wall, bad, amp_max, std::hypot(re, im) / characters, rss);
    std::fflush(stdout);
  }
  const bool vk_ok = ctx.validation_message_count() == 0;
  tally.print_verdict(bound);
  std::printf("; validation messages %llu (%s)\n", static_cast<unsigned long long>(ctx.validation_message_count()),
              vk_ok ? "ok" : "FAIL");
  return tally.ok(bound) && vk_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run_soak(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gpu_soak: error: %s\n", e.what());
    return 1;
  }
}
