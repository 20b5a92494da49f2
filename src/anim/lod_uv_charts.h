#pragma once
// Texture coordinates for the triangles of a position-only simplification (meshopt_simplifySloppy)
// of a textured mesh. The sloppy simplifier welds vertices by position alone, so one of its
// triangles may take its corners from different UV charts (islands of the texture atlas joined
// only through seams, i.e. duplicated vertices); interpolating between such corners sweeps
// across unrelated parts of the atlas and paints colours the model does not have (the far
// KayKit Knights' orange helmets). Triangles whose corners share a chart keep their UVs; every
// other triangle gets one UV on all three corners: the colour that covers most of the source
// surface it replaces.
#include <cstdint>
#include <vector>

#include "anim/skinned_mesh.h"

namespace crowdsynth {

// `source`: the mesh that was simplified (with uvs); `coarse`: a triangle list indexing
// `source`'s vertices. Returns `source` plus one new vertex per corner of each chart-straddling
// triangle (a copy of the corner with the chosen UV), and rewrites `coarse` to use them.
//
// The chosen UV: every source triangle is given to the nearest coarse triangle facing the same
// side (its centroid's distance to the triangle; the nearest of all when none faces that side);
// of the source triangles a straddling coarse triangle received, the chart with the most area
// wins, and the UV is the centroid UV of that chart's largest such triangle (the first corner's
// UV when it received none). Cost: source triangles x coarse triangles point-triangle distances.
// A mesh without uvs is returned unchanged. Throws std::invalid_argument if `coarse` is not a
// triangle list of valid indices.
SkinnedMesh assign_chart_uvs(const SkinnedMesh& source, std::vector<uint32_t>& coarse);

// The UV chart of each vertex of `mesh`: vertices joined by a triangle edge share a chart; ids are
// 0, 1, ... in order of the first vertex of each chart. Vertices no triangle uses get their own.
std::vector<uint32_t> uv_charts(const SkinnedMesh& mesh);

}  // namespace crowdsynth
