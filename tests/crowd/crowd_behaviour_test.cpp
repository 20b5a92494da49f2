// Locomotion from foot contacts (slip, speed from cadence, one-step-late feedback), following,
// synchronization of coupled crowds and determinism of scene runs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "anim/humanoid_mesh.h"
#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

// A CrowdAnimation whose feedback is one step late, as the GPU one's: the contract's other case.
class DelayedFeedback final : public CrowdAnimation {
 public:
  explicit DelayedFeedback(CpuCrowdAnimation& inner) : inner_(inner), delayed_(inner.feedback().begin(), inner.feedback().end()) {}
  int count() const override { return inner_.count(); }
  int style_count() const override { return inner_.style_count(); }
  std::span<CharacterControl> controls() override { return inner_.controls(); }
  std::span<float> blends() override { return inner_.blends(); }
  void set_coupling(const CouplingGraph* g) override { inner_.set_coupling(g); }
  void set_coupling_strength(float s) override { inner_.set_coupling_strength(s); }
  void step(double dt) override {
    delayed_.assign(inner_.feedback().begin(), inner_.feedback().end());
    inner_.step(dt);
  }
  std::span<const CharacterFeedback> feedback() const override { return delayed_; }

 private:
  CpuCrowdAnimation& inner_;
  std::vector<CharacterFeedback> delayed_;
};

const char* kWalker = R"({"duration": 20, "groups": [{"count": 1, "style": "straight", "phase_spread": 0,
  "placement": {"pattern": "points", "points": [[0, 0]]}}]})";

// Measured with the default model, straight style, 60 Hz: anchored-foot slip mean 1.18 mm, p99
// 3.8 mm per step (CPU) with the learner 0.1 model; p99 8.1 mm with the re-learned 0.2 model
// (its stance ankle rolls more). The glide the foot contacts replace (root at constant speed)
// slips the planted foot by the whole ripple of the foot's heading-frame speed. Bounds: mean
// 2 mm, p99 12 mm.
TEST(FootLocomotion, StanceFootSlipIsSmall) {
  const Scene s = test::scene_from(kWalker);
  SceneRunner run(s, test::default_model());
  run.run_until(s.duration);
  const MetricsReport r = run.report();
  EXPECT_GT(r.anchored_slip.samples, 1000);
  EXPECT_LT(r.anchored_slip.mean, 2.0e-3);
  EXPECT_LT(r.anchored_slip.p99, 12.0e-3);
  EXPECT_LT(r.max_penetration, 1e-3);
  EXPECT_GT(r.contact_events, 30);  // ~2 per 1.17 s cycle
  // It walks at about the style's speed: stride x cadence.
  EXPECT_NEAR(r.mean_speed, test::default_model().styles[0].speed, 0.15);
}

TEST(FootLocomotion, SpeedFollowsCadence) {
  double speed[2];
  for (int k = 0; k < 2; ++k) {
    const Scene s = test::scene_from(kWalker);
    SceneRunner run(s, test::default_model());
    // Drive the cadence through the following factor's route: scale the setup's jitter factor.
    const_cast<CrowdSetup&>(run.simulation().setup()).cadence_factor[0] = k == 0 ? 1.0f : 1.3f;
    run.run_until(4.0);
    const glm::vec2 p0 = run.simulation().positions()[0];
    run.run_until(14.0);
    speed[k] = glm::length(run.simulation().positions()[0] - p0) / 10.0;
  }
  EXPECT_NEAR(speed[1] / speed[0], 1.3, 0.05) << speed[0] << " " << speed[1];
}

// Measured: with feedback one step late (horizon 2 steps) the mean anchored-foot slip is 4.4 mm
// per step, against 1.2 mm on time: the extrapolation's error grows with the horizon squared.
TEST(FootLocomotion, OneStepLateFeedbackStillWalksWithoutSkating) {
  const Scene s = test::scene_from(kWalker);
  const SynergyModel& m = test::default_model();
  const CrowdSetup setup = make_crowd_setup(s, m);
  const auto ib = make_humanoid_mesh(m.skeleton).inverse_bind;
  CpuCrowdAnimation cpu(m, ib, setup.controls, setup.blends, setup.phase);
  DelayedFeedback late(cpu);
  SimulationOptions o;
  o.feedback_lag = 1;
  CrowdSimulation sim(s, m, setup, late, o);
  CrowdMetrics metrics(sim);
  while (sim.time() < s.duration) {
    sim.step();
    metrics.observe(sim);
  }
  const MetricsReport r = metrics.report(sim, 10);
  EXPECT_LT(r.anchored_slip.mean, 6.0e-3);
  EXPECT_NEAR(r.mean_speed, m.styles[0].speed, 0.2);
}

// Large single-step slips came from heading chatter: the predictive term switched on and off as a
// neighbour's relative velocity flickered between approaching and receding (NavigationParams::
// predict_ramp), and the one-stage turn blend passed the flicker on to the stride. Measured on the
// emotions scene (24 walkers shuttling around a pillar, first 20 s): max anchored slip 59.6 mm per
// step with the switched term, 32.1 mm with the ramp (one-stage turn blend); with the three-stage
// turn blend (crowd_simulation.cpp) 29.9 mm with the ramp and 33.8 mm even with the switched term;
// with the body separation and the avoidance gains it came with (avoid 2, predict 2.5) 33.1 mm
// with the ramp and 58.2 mm switched. Steering at 10 Hz (NavigationParams::steer_hz; the rates
// held between evaluations): 45.1 mm with the ramp (one step; mean 1.49 mm, p99 6.7 mm against
// 1.58 and 8.3 mm at 60 Hz). With the smoothed root and foot plants (foot_locomotion.h:
// RootSmoothing, the slip measured on the drawn ankle) the plants hold the feet with or without
// the ramp (21.9 and 20.9 mm), and the flicker showed in the joints instead (learner 0.3 model):
// max joint jerk 21,860 rad/s^3 with the ramp, 48,789 switched, where one walker alone in the
// same styles (straight, angry, elated, as below) peaks at 14,033 (ratios 1.56 and 3.48). The
// style-balanced model (learner 0.5)
// jerks less at the flicker: 25,427 with the ramp, 18,595 switched, one walker alone 14,940
// (1.70 and 1.24; a maximum over 24 walkers and 20 s against one walker's over 12 s). Bounds:
// 50 mm both; the crowd with the ramp within 2x of the largest steady walker's jerk.
// The largest joint-angle jerk of one walker in straight walking, with these emotion changes.
double max_jerk_of(const char* emotions, double seconds) {
  const std::string json = std::string(R"({"duration": 12, "groups": [{"count": 1, "style": "straight", "phase_spread": 0,
    "placement": {"pattern": "points", "points": [[0, 0]]})") +
                           (*emotions ? std::string(R"(, "emotions": )") + emotions : std::string()) + "}]}";
  const Scene s = test::scene_from(json);
  SceneRunner run(s, test::default_model());
  run.run_until(seconds);
  const MetricsReport r = run.report(10);
  EXPECT_TRUE(r.jerk_measured);
  return r.max_jerk;
}

TEST(FootLocomotion, NoChatterSlipsInTheEmotionsScene) {
  Scene s = test::shipped_scene("emotions");
  SceneRunner run(s, test::default_model());
  run.run_until(20.0);
  const MetricsReport ramped = run.report(10);
  s.navigation.predict_ramp = 0.0f;
  SceneRunner switched(s, test::default_model());
  switched.run_until(20.0);
  const MetricsReport plain = switched.report(10);
  // The scene's styles, each walked steadily by one walker alone.
  const double steady = std::max({max_jerk_of("", 12.0), max_jerk_of(R"([{"at": 0, "over": 0.001, "style": "angry"}])", 12.0),
                                  max_jerk_of(R"([{"at": 0, "over": 0.001, "style": "elated"}])", 12.0)});
  std::printf("max anchored slip: %.1f mm with the ramp, %.1f mm switched; max jerk %.0f and %.0f rad/s^3, "
              "one steady walker %.0f\n",
              ramped.anchored_slip.max * 1e3, plain.anchored_slip.max * 1e3, ramped.max_jerk, plain.max_jerk, steady);
  ASSERT_TRUE(ramped.jerk_measured && plain.jerk_measured);
  EXPECT_LT(ramped.anchored_slip.max, 0.050);
  EXPECT_LT(plain.anchored_slip.max, 0.050);
  EXPECT_LT(ramped.max_jerk, 2.0 * steady) << "the crowd's turns and avoidance jerk the joints";
}

// Style-blend smoothness: one walker changes emotion (straight -> angry, linear over `over`
// seconds); the largest joint-angle jerk of the run must stay within 2x that of a steady walk in
// either style. An abrupt change (one step) must exceed it, or the bound would not mean anything.
// Measured (default model, 60 Hz, 12 s): steady straight 1,789 rad/s^3, steady angry 19,732,
// straight -> angry over 2 s 19,464, over one step 265,454.
TEST(StyleMorphing, EmotionTransitionJerkStaysWithinTwiceTheSteadyWalk) {
  const double straight = max_jerk_of("", 12.0);
  const double angry = max_jerk_of(R"([{"at": 0, "over": 0.001, "style": "angry"}])", 12.0);
  const double steady = std::max(straight, angry);
  const double smooth = max_jerk_of(R"([{"at": 5, "over": 2, "style": "angry"}])", 12.0);
  const double abrupt = max_jerk_of(R"([{"at": 5, "over": 0.001, "style": "angry"}])", 12.0);
  EXPECT_GT(straight, 0.0);
  EXPECT_LE(smooth, 2.0 * steady) << "straight " << straight << " angry " << angry << " transition " << smooth;
  EXPECT_GT(abrupt, 2.0 * steady) << "abrupt " << abrupt;
}

TEST(Following, FollowerDistanceConvergesToTheDesiredValue) {
  const Scene s = test::scene_from(R"({"duration": 40, "groups": [{"count": 2, "style": "straight",
    "behaviour": "follow_chain", "heading": 0, "placement": {"pattern": "points", "points": [[0, 0], [0, -5]]},
    "goal": [0, 200], "follow": {"distance": 1.5, "kappa": 1.0}}]})");
  SceneRunner run(s, test::default_model());
  run.run_until(25.0);
  double sum = 0.0;
  int n = 0;
  while (run.simulation().time() < 40.0) {
    run.step();
    const auto p = run.simulation().positions();
    sum += glm::length(p[0] - p[1]);
    ++n;
  }
  EXPECT_NEAR(sum / n, 1.5, 0.2);
}

// The following scene's chain of 8 walks its head's path round the route's corners
// (crowd/follow_trail.h): no member strays far from the path its head walked, and none walks
// much farther than its head. Measured over 40 s: at most 0.46 m from the head's path, paths up
// to 1.010 of the head's from 5 s on; heading at the predecessor (pursuit), each member overshot
// the corner about a metre more than the one before: 8.74 m and 1.289. Bounds 1 m and 1.05.
TEST(Following, AChainWalksItsHeadsPath) {
  const Scene s = test::shipped_scene("following");
  ASSERT_EQ(s.groups[0].count, 8);
  SceneRunner run(s, test::default_model());
  std::vector<std::vector<glm::vec2>> path(8);
  while (run.simulation().time() < s.duration) {
    run.step();
    const auto p = run.simulation().positions();
    for (size_t i = 0; i < 8; ++i) path[i].push_back(p[i]);
  }
  // The members start on the line behind the head: the path begins 30 m back along it.
  path[0].insert(path[0].begin(), path[0][0] - 30.0f * glm::normalize(path[0][60] - path[0][0]));
  auto distance_to_head = [&](glm::vec2 q, size_t upto) {
    double best = 1e30;
    for (size_t k = 1; k <= upto + 1; ++k) {
      const glm::vec2 a = path[0][k - 1], ab = path[0][k] - a;
      const float len2 = glm::dot(ab, ab);
      const float u = len2 > 0.0f ? std::clamp(glm::dot(q - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
      best = std::min(best, double(glm::length(q - (a + u * ab))));
    }
    return best;
  };
  auto length_from = [&](size_t i, size_t from) {
    double l = 0.0;
    for (size_t k = from + 1; k < path[i].size(); ++k) l += glm::length(path[i][k] - path[i][k - 1]);
    return l;
  };
  const size_t start = size_t(5.0 / s.dt);
  const double head = length_from(0, start + 1);
  double worst = 0.0, longest = 0.0;
  for (size_t i = 1; i < 8; ++i) {
    for (size_t k = start; k < path[i].size(); k += 6) worst = std::max(worst, distance_to_head(path[i][k], k));
    longest = std::max(longest, length_from(i, start) / head);
  }
  EXPECT_LT(worst, 1.0) << "a member strayed from its head's path";
  EXPECT_LT(longest, 1.05) << "a member walked farther than its head";
}

// The following scene's squad of 7 wheels round its leader's corners as a column does: no member
// turns much more than its leader. Measured over 40 s (total heading change): at most 1.22x the
// leader's, the member 3 m inside the corners 1.13x; with the places fixed in the leader's frame
// (the previous release) up to 2.98x, the member 3 m inside looping round the leader at each
// corner; on the path with the path's own direction at its place (crowd/follow_trail.cpp:
// kPlaceSpan), that member 2.53x. Bound 1.3x.
TEST(Following, ASquadWheelsRoundCorners) {
  const Scene s = test::shipped_scene("following");
  ASSERT_EQ(s.groups[1].count, 7);
  const size_t first = size_t(s.groups[0].count);
  SceneRunner run(s, test::default_model());
  std::vector<double> turned(7, 0.0);
  std::vector<float> last(run.simulation().headings().begin() + long(first),
                          run.simulation().headings().begin() + long(first + 7));
  while (run.simulation().time() < s.duration) {
    run.step();
    for (size_t k = 0; k < 7; ++k) {
      const float h = run.simulation().headings()[first + k];
      turned[k] += std::fabs(std::remainder(double(h - last[k]), 2.0 * std::numbers::pi));
      last[k] = h;
    }
  }
  ASSERT_GT(turned[0], 2.5) << "the leader turns its route's corners";
  for (size_t k = 1; k < 7; ++k) EXPECT_LT(turned[k], 1.3 * turned[0]) << "member " << k;
}

// Followers stand behind a head that has stopped at its goal: a chain of 5 single file at its
// follow distance, a squad of 4 at its formation places. Measured after 30 s (their heads
// arrived at 8-9 s): 1.35-1.51 m between chain neighbours, squad members at most 0.27 m from
// their places, none moving (0.000 m in the last second); without the follower's pace held to
// its leader's (crowd_simulation.cpp: behaviour) they walked on past their heads at their
// slowest following cadence and milled round them: 0.99-2.69 m, 3.50 m, 1.68 m.
TEST(Following, FollowersStandBehindAStandingHead) {
  const Scene s = test::scene_from(R"({"duration": 30, "seed": 3, "groups": [
    {"count": 5, "style": "straight", "behaviour": "follow_chain", "heading": 0,
     "placement": {"pattern": "line", "from": [0, 0], "to": [0, -6]}, "goals": [[0, 12]]},
    {"count": 4, "style": "brisk", "behaviour": "follow_leader", "heading": 0,
     "placement": {"pattern": "points", "points": [[10, 0], [9, -1.5], [11, -1.5], [10, -3]]},
     "goals": [[10, 12]]}]})");
  SceneRunner run(s, test::default_model());
  run.run_until(29.0);
  const std::vector<glm::vec2> before(run.simulation().positions().begin(), run.simulation().positions().end());
  run.run_until(30.0);
  const auto p = run.simulation().positions();
  double fastest = 0.0, gap_lo = 1e9, gap_hi = 0.0, off = 0.0;
  for (size_t i = 0; i < 9; ++i) fastest = std::max(fastest, double(glm::length(p[i] - before[i])));
  for (size_t i = 1; i < 5; ++i) {
    const double gap = glm::length(p[i] - p[i - 1]);
    gap_lo = std::min(gap_lo, gap);
    gap_hi = std::max(gap_hi, gap);
    EXPECT_LT(p[i].y, p[0].y - 1.0f) << "chain member " << i << " is not behind its head";
  }
  const glm::vec2 place[3] = {{-1.0f, -1.5f}, {1.0f, -1.5f}, {0.0f, -3.0f}};
  for (size_t k = 0; k < 3; ++k) off = std::max(off, double(glm::length(p[6 + k] - (p[5] + place[k]))));
  EXPECT_GT(gap_lo, 1.2);
  EXPECT_LT(gap_hi, 2.0);
  EXPECT_LT(off, 0.7);
  EXPECT_LT(fastest, 0.05);
}

// Measured: the 1,000-character march's block (random group graph, degree 6, gain 1 per edge;
// contraction margin +2.7; coupling faded in over the scene's 2 s) reaches r >= 0.99 at 2.5 s
// from uniformly random phases (the shipped scene starts them within 0.7 of a cycle: 2.0 s).
// Bound 6 s. Uncoupled, r stays near 1/sqrt(1000).
TEST(Synchronization, ThousandCoupledCharactersFallIntoStep) {
  Scene s = test::shipped_scene("march");
  s.groups[0].phase_spread = 1.0f;
  SceneRunner run(s, test::default_model());
  EXPECT_LT(gait_order_parameter(run.simulation().feedback()), 0.2);
  run.run_until(8.0);
  const MetricsReport r = run.report(60);
  EXPECT_GT(r.coupling_start.margin, 0.0);
  EXPECT_GE(r.time_to_order_099, 0.0);
  EXPECT_LE(r.time_to_order_099, 6.0);
  EXPECT_GE(r.final_order, 0.99);

  s.groups[0].coupling.topology = GroupTopology::None;
  SceneRunner free(s, test::default_model());
  free.run_until(8.0);
  EXPECT_LT(free.report(10).final_order, 0.3);
}

// Falling into step must not stall the crowd. Velocity coupling between oscillators far out of
// phase damps their amplitude, and the maps turn a damped oscillator into a short step: the march
// as shipped before (phases over the whole cycle, gain 2 per edge, 1 s ramp) walked its first
// seconds at 0.82 / 0.36 / 0.45 / 0.86 m/s against 1.19 m/s in step (a second's mean root speed
// over the block; its strides 0.15-0.24 m a second against 0.7 m, pelvis ripple 1.5-1.6). As
// shipped now (phases within 0.7 of a cycle, gain 1, 2 s ramp): 1.15 / 1.10 / 1.20 / 1.21 m/s,
// in step (r >= 0.99) at 2.0 s.
TEST(Synchronization, TheMarchKeepsItsPaceWhileFallingIntoStep) {
  const Scene s = test::shipped_scene("march");
  SceneRunner run(s, test::default_model());
  const int n = run.simulation().count();
  std::vector<glm::vec2> last(run.simulation().positions().begin(), run.simulation().positions().end());
  std::vector<double> second_speed;
  double path = 0.0;
  int steps = 0;
  while (run.simulation().time() < 6.0 - 1e-9) {
    run.step();
    const auto p = run.simulation().positions();
    for (int c = 0; c < n; ++c) path += glm::length(p[size_t(c)] - last[size_t(c)]);
    last.assign(p.begin(), p.end());
    if (++steps % 60 == 0) {
      second_speed.push_back(path / n);  // metres in one second
      path = 0.0;
    }
  }
  ASSERT_EQ(second_speed.size(), 6u);
  const double in_step = second_speed.back();
  EXPECT_GT(in_step, 1.0);
  for (size_t k = 0; k < second_speed.size(); ++k)
    EXPECT_GT(second_speed[k], 0.85 * in_step) << "second " << k << ": " << second_speed[k] << " m/s";
  EXPECT_GE(run.report(60).final_order, 0.99);
}

// Coupling switched on at full strength yanks the phases of dancers who start out of step: the
// gait runs far too fast or slow for the first steps. Faded in over the scene's coupling ramp
// (1 s by default) it does not. Measured on the folk-dance ring (gain 25), first 2 s: with the
// root anchored to the planted foot, max anchored slip 13.8 mm with the ramp, 171 mm without;
// with the smoothed root and foot plants (foot_locomotion.h) the plants hold the feet either way
// (4.5 and 11.2 mm) and the yank shows in the joints: max joint jerk 18,418 rad/s^3 with the
// ramp, 34,764 without.
TEST(Synchronization, CouplingFadesInWithoutStartUpYanks) {
  Scene s = test::shipped_scene("folk-dance");
  ASSERT_GT(s.coupling.ramp, 0.0);
  SceneRunner ramped(s, test::default_model());
  ramped.run_until(2.0);
  const MetricsReport with_ramp = ramped.report(10);
  s.coupling.ramp = 0.0;
  SceneRunner switched(s, test::default_model());
  switched.run_until(2.0);
  const MetricsReport without = switched.report(10);
  std::printf("ramped: slip %.1f mm, jerk %.0f rad/s^3; switched: slip %.1f mm, jerk %.0f rad/s^3\n",
              with_ramp.anchored_slip.max * 1e3, with_ramp.max_jerk, without.anchored_slip.max * 1e3, without.max_jerk);
  ASSERT_TRUE(with_ramp.jerk_measured && without.jerk_measured);
  EXPECT_LT(with_ramp.anchored_slip.max, 0.025);
  EXPECT_LT(without.anchored_slip.max, 0.025) << "the plants hold the feet while the phases are yanked";
  EXPECT_GT(without.max_jerk, 1.5 * with_ramp.max_jerk);
}

// A squad follower's cadence used to follow the distance to its aim point step by step; the
// planted-foot extrapolation amplifies a step-to-step alternation of the feet into the root, and
// the loop through the distance rang up (following scene, a squad member at 30.8 s: root jumps of
// +-0.14 m, 182 mm anchored slip in one step). The follow factor is now low-passed like the
// speed factor. Measured over the whole 40 s: max 63.9 mm (p99 13.0). Bound 100 mm.
TEST(Following, FollowersDoNotRingUpTheirCadence) {
  const Scene s = test::shipped_scene("following");
  SceneRunner run(s, test::default_model());
  run.run_until(s.duration);
  const MetricsReport r = run.report(10);
  EXPECT_LT(r.anchored_slip.max, 0.1) << "max anchored slip " << r.anchored_slip.max * 1e3 << " mm";
}

// A looping route counts every waypoint reached and every lap; its arrival is the end of the
// first lap. One walker around a square of 8 m sides at ~1.2 m/s: a lap takes ~27 s (26.6-26.8
// s measured with the learner 0.3 and 0.4 models), so 40 s give 5 waypoints and 1 lap. (A
// shuttle between two points is a poor test of counting: its U-turn starts where the goal term
// sin(phi_goal - phi) is zero, so how long it takes depends on how far the walker drifted off
// the line, 2.2 s with one model and 3.7 s with another.)
TEST(Goals, LoopingRoutesCountWaypointsAndLaps) {
  const Scene s = test::scene_from(R"({"duration": 40, "groups": [{"count": 1, "style": "straight",
    "heading": 0, "placement": {"pattern": "points", "points": [[0, 0]]},
    "goals": [[0, 8], [8, 8], [8, 0], [0, 0]], "loop": true}]})");
  SceneRunner run(s, test::default_model());
  run.run_until(s.duration);
  const MetricsReport r = run.report();
  EXPECT_EQ(r.with_goal, 1);
  EXPECT_EQ(r.looping, 1);
  EXPECT_GE(r.waypoints_reached, 5);
  EXPECT_LE(r.waypoints_reached, 8);
  EXPECT_EQ(r.laps, r.waypoints_reached / 4);
  EXPECT_EQ(r.reached_any, 1);
  ASSERT_EQ(r.arrivals, 1);
  EXPECT_GT(r.mean_arrival, 20.0);  // four legs of 8 m
  EXPECT_LT(r.mean_arrival, 35.0);
}

TEST(Determinism, SameSceneAndSeedGiveIdenticalMetrics) {
  const Scene s = test::shipped_scene("default");
  std::string json[2];
  for (int k = 0; k < 2; ++k) {
    SimulationOptions o;
    o.threads = k + 1;
    SceneRunner run(s, test::default_model(), true, o);
    run.run_until(6.0);
    json[k] = metrics_json(run.report(), true);
  }
  EXPECT_EQ(json[0], json[1]);
  Scene other = s;
  other.seed = s.seed + 1;
  SceneRunner run(other, test::default_model());
  run.run_until(6.0);
  EXPECT_NE(metrics_json(run.report(), true), json[0]);
}

}  // namespace
}  // namespace crowdsynth
