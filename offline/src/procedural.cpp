#include "lrc/offline/procedural.hpp"

#include <cmath>

namespace lrc::offline {

namespace {
constexpr double kPi = 3.14159265358979323846;
uint32_t u32(int v) { return static_cast<uint32_t>(v); }
}  // namespace

Mesh make_uv_sphere(int stacks, int segments, double radius) {
  Mesh m;
  m.positions.push_back({0, 0, radius});  // north pole
  for (int s = 1; s < stacks; ++s) {
    const double theta = kPi * s / stacks;
    for (int k = 0; k < segments; ++k) {
      const double phi = 2 * kPi * k / segments;
      m.positions.push_back({radius * std::sin(theta) * std::cos(phi), radius * std::sin(theta) * std::sin(phi),
                             radius * std::cos(theta)});
    }
  }
  m.positions.push_back({0, 0, -radius});  // south pole
  const uint32_t south = u32(static_cast<int>(m.positions.size()) - 1);
  auto ring = [&](int s, int k) { return u32(1 + (s - 1) * segments + (k % segments)); };
  for (int k = 0; k < segments; ++k) m.faces.push_back({0, ring(1, k), ring(1, k + 1)});
  for (int s = 1; s + 1 < stacks; ++s)
    for (int k = 0; k < segments; ++k) {
      m.faces.push_back({ring(s, k), ring(s + 1, k), ring(s + 1, k + 1)});
      m.faces.push_back({ring(s, k), ring(s + 1, k + 1), ring(s, k + 1)});
    }
  for (int k = 0; k < segments; ++k) m.faces.push_back({south, ring(stacks - 1, k + 1), ring(stacks - 1, k)});
  return m;
}

Mesh make_grid(int nx, int ny) {
  Mesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = double(i) / nx, y = double(j) / ny;
      m.positions.push_back({x, y, 0.2 * std::exp(-10 * ((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5)))});
    }
  auto id = [&](int i, int j) { return u32(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

Mesh make_fan(int valence) {
  Mesh m;
  m.positions.push_back({0, 0, 0.3});
  for (int r = 1; r <= 2; ++r)
    for (int k = 0; k < valence; ++k) {
      const double phi = 2 * kPi * (k + 0.5 * (r - 1)) / valence;
      m.positions.push_back({r * std::cos(phi), r * std::sin(phi), 0.3 - 0.15 * r});
    }
  auto ring = [&](int r, int k) { return u32(1 + (r - 1) * valence + ((k % valence) + valence) % valence); };
  for (int k = 0; k < valence; ++k) m.faces.push_back({0, ring(1, k), ring(1, k + 1)});
  for (int k = 0; k < valence; ++k) {
    m.faces.push_back({ring(1, k), ring(2, k), ring(1, k + 1)});
    m.faces.push_back({ring(1, k + 1), ring(2, k), ring(2, k + 1)});
  }
  return m;
}

Mesh make_bar(int segments, int rings, double radius, double length) {
  Mesh m;
  for (int r = 0; r < rings; ++r) {
    const double z = length * r / (rings - 1);
    for (int k = 0; k < segments; ++k) {
      const double phi = 2 * kPi * k / segments;
      m.positions.push_back({radius * std::cos(phi), radius * std::sin(phi), z});
    }
  }
  const uint32_t bottom = u32(static_cast<int>(m.positions.size()));
  m.positions.push_back({0, 0, 0});
  const uint32_t top = bottom + 1;
  m.positions.push_back({0, 0, length});
  auto id = [&](int r, int k) { return u32(r * segments + (k % segments)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < segments; ++k) {
      m.faces.push_back({id(r, k), id(r, k + 1), id(r + 1, k + 1)});
      m.faces.push_back({id(r, k), id(r + 1, k + 1), id(r + 1, k)});
    }
  for (int k = 0; k < segments; ++k) {
    m.faces.push_back({bottom, id(0, k + 1), id(0, k)});
    m.faces.push_back({top, id(rings - 1, k), id(rings - 1, k + 1)});
  }
  return m;
}

}  // namespace lrc::offline
