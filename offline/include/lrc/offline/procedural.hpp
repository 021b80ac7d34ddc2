// Procedural meshes for tests, benchmarks and samples: closed, consistently
// CCW-outward (or open with a consistent orientation), made by our own code.
#pragma once

#include "lrc/offline/mesh.hpp"

namespace lrc::offline {

// Latitude-longitude sphere of radius r: two poles of valence `segments`.
Mesh make_uv_sphere(int stacks, int segments, double radius = 1.0);
// Open height-field grid over [0,1]^2 with a smooth bump: one boundary loop.
Mesh make_grid(int nx, int ny);
// Open disk: one centre vertex of valence `valence` and two rings around it.
Mesh make_fan(int valence);
// Closed capped tube along +z from z = 0 to `length`, `segments` around, `rings`
// cross-sections (including both ends), each cap a fan to a centre vertex.
Mesh make_bar(int segments, int rings, double radius, double length);

}  // namespace lrc::offline
