// The coupling graph's spectral report: per connected component as well as for the whole graph.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

// Two groups, each coupled on a complete graph and not to each other: the whole graph is
// disconnected (lambda_2 = 0, margin = -lambda k < 0), yet each group alone is guaranteed to
// synchronize, which the per-component margins say.
TEST(CrowdCoupling, SeparateGroupsReportAPositiveMarginPerComponent) {
  const Scene s = test::scene_from(R"({"duration": 1, "groups": [
    {"count": 6, "style": "straight", "placement": {"pattern": "grid", "center": [0, 0]},
     "coupling": {"topology": "complete", "gain": 2}},
    {"count": 9, "style": "straight", "placement": {"pattern": "grid", "center": [40, 0]},
     "coupling": {"topology": "ring", "gain": 2}},
    {"count": 3, "style": "straight", "placement": {"pattern": "grid", "center": [-40, 0]}}]})");
  const SynergyModel& m = test::default_model();
  const CrowdSetup setup = make_crowd_setup(s, m);
  CrowdCoupling coupling(s, setup.group_of, m.oscillator, int(m.sources));
  coupling.rebuild(std::vector<glm::vec2>(size_t(s.count()), glm::vec2(0.0f)));
  const CouplingReport r = coupling.report(300);
  EXPECT_NEAR(r.lambda2, 0.0, 1e-6);
  EXPECT_LT(r.margin, 0.0);
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_EQ(r.uncoupled, 3);
  // Largest first: the ring of 9 (characters 6..14), then the complete graph of 6.
  EXPECT_EQ(r.components[0].size, 9);
  EXPECT_EQ(r.components[0].first, 6);
  EXPECT_EQ(r.components[1].size, 6);
  EXPECT_EQ(r.components[1].first, 0);
  // Complete graph of 6 with weight w: lambda_2 = 6 w; ring of 9: 2 w (1 - cos(2 pi / 9)).
  const double w = 2.0 / m.oscillator.beta * coupling.weight_scale();
  EXPECT_NEAR(r.components[1].lambda2, 6.0 * w, 1e-4 * w);
  EXPECT_NEAR(r.components[0].lambda2, 2.0 * w * (1.0 - std::cos(2.0 * 3.14159265358979 / 9.0)), 1e-4 * w);
  EXPECT_NEAR(r.components[1].margin, between_character_margin(m.oscillator, r.components[1].lambda2), 1e-9);
  EXPECT_DOUBLE_EQ(r.min_component_margin, std::min(r.components[0].margin, r.components[1].margin));
  EXPECT_EQ(r.components_positive, int(r.components[0].margin > 0) + int(r.components[1].margin > 0));
  EXPECT_GT(r.components[1].margin, 0.0);
}

}  // namespace
}  // namespace crowdsynth
