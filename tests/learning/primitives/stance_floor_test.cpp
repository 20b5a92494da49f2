// Levelling the styles' synthesized stance onto the floor: the shift is exactly the difference
// to the target, so a levelled model needs none, and a raised target raises every style by it.
#include "primitives/stance_floor.h"

#include <gtest/gtest.h>

#include "io/model_file.h"
#include "data/retarget_to_canonical.h"
#include "support/test_data.h"

namespace crowdsynth::learn {
namespace {

TEST(StanceFloor, ShiftsTheRootHeightMeanByTheStanceError) {
  SynergyModel m = load_model(test::source_dir() / "assets" / "default_model.csm");
  // The committed model was levelled when it was learned.
  for (double s : level_stance_floor(m, kCanonicalStanceAnkleHeight)) EXPECT_NEAR(s, 0.0, 1e-4);
  const SynergyModel before = m;
  const std::vector<double> up = level_stance_floor(m, kCanonicalStanceAnkleHeight + 0.02);
  ASSERT_EQ(up.size(), m.styles.size());
  for (size_t s = 0; s < up.size(); ++s) {
    EXPECT_NEAR(up[s], 0.02, 1e-4) << m.styles[s].name;
    // Only the root height mean moved.
    size_t changed = 0;
    for (size_t i = 0; i < m.styles[s].means.size(); ++i) changed += m.styles[s].means[i] != before.styles[s].means[i];
    EXPECT_EQ(changed, 1u);
  }
  for (double s : level_stance_floor(m, kCanonicalStanceAnkleHeight + 0.02)) EXPECT_NEAR(s, 0.0, 1e-4);
}

}  // namespace
}  // namespace crowdsynth::learn
