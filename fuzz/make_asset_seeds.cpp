// Writes tiny valid assets (float and double, 2 ROIs, 3 handles; one with render
// attributes) as seeds for
// fuzz_asset_load: make_asset_seeds OUTPUT_DIR.
#include "lrc/offline/bake.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"

#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  using namespace lrc::offline;
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_asset_seeds OUTPUT_DIR\n");
    return 2;
  }
  const Mesh bar = make_bar(4, 8, 0.1, 1.0);
  std::vector<RoiSpec> rois(2);
  rois[0].name = "low";
  rois[1].name = "high";
  HandleSpec ring, tip, side;
  ring.name = "ring", tip.name = "tip", side.name = "side";
  for (uint32_t v = 0; v < bar.positions.size(); ++v) {
    const Eigen::Vector3d& x = bar.positions[v];
    if (x.z() > 0.05 && x.z() < 0.65) rois[0].region.push_back(v);
    if (x.z() > 0.05 && x.z() < 0.65 && std::fabs(x.z() - 2.0 / 7.0) < 0.01) ring.vertices.push_back(v);
    if (x.z() > 0.6) rois[1].region.push_back(v);
    if (x.z() > 0.99)
      tip.vertices.push_back(v);
    else if (x.z() > 0.6 && std::fabs(x.z() - 6.0 / 7.0) < 0.01 && x.x() > 0.05)
      side.vertices.push_back(v);
  }
  rois[0].handles = {ring};
  rois[1].handles = {tip, side};
  try {
    const Topology topo = build_topology(bar);
    for (Precision p : {Precision::single, Precision::double_precision}) {
      BakeOptions options;
      options.precision = p;
      const BakeResult r = bake_asset(bar, {}, topo, rois, options);
      const std::string path =
          std::string(argv[1]) + (p == Precision::single ? "/bar-float.lrc" : "/bar-double.lrc");
      lrc::tools::write_file_or_throw(path, r.bytes);
      std::printf("%s: %zu bytes\n", path.c_str(), r.bytes.size());
    }
    // With render attributes (UVs, flat-shaded normal groups, tangents): the
    // optional sections' checks get fuzzed too.
    RenderTopology render;
    RenderAttributes attributes;
    attributes.uv_sets.emplace_back();
    for (const Face& f : bar.faces) {
      Face rf;
      for (int c = 0; c < 3; ++c) {
        rf[c] = uint32_t(render.render_to_vertex.size());
        render.render_to_vertex.push_back(f[c]);
        attributes.normal_groups.push_back(rf[c]);
        const Eigen::Vector3d& x = bar.positions[f[c]];
        attributes.uv_sets[0].emplace_back(float(x.x()), float(x.z()));
        attributes.tangents.emplace_back(1.0f, 0.0f, 0.0f, c == 0 ? -1.0f : 1.0f);
      }
      render.faces.push_back(rf);
    }
    const BakeResult r = bake_asset(bar, render, attributes, topo, rois);
    const std::string path = std::string(argv[1]) + "/bar-attributes.lrc";
    lrc::tools::write_file_or_throw(path, r.bytes);
    std::printf("%s: %zu bytes\n", path.c_str(), r.bytes.size());
  } catch (const Error& e) {
    std::fprintf(stderr, "make_asset_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
