#pragma once
// The frame passes of a crowd posed by the GPU animation in its own submissions (one per
// simulation step, or one per recorded frame): culling, shadow and draw of an
// AnimatedCrowdRenderer. The animation's timestamps are written where its passes would be, so
// the GPU timings keep their layout. Used by `render`, `bench` and the viewer.
#include "render/animated_crowd_renderer.h"
#include "render/offscreen_renderer.h"

namespace crowdsynth {

// The passes reference `renderer`, which must outlive them.
FramePasses animated_crowd_passes(AnimatedCrowdRenderer& renderer);

}  // namespace crowdsynth
