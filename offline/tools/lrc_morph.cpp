// lrc-morph: rotation-aware in-betweens of two poses with identical connectivity
// (paper Sec. 4.1; docs/morph.md).
//
//   lrc-morph A B --t T -o out.obj
//   lrc-morph A B --steps N -o frames/out_%d.obj     (t = k/(N-1), k = 0..N-1)
//   lrc-morph A B --repair ...                        (topology repair planned on A)
#include "atomic_file.hpp"
#include "lrc/offline/encoding.hpp"
#include "lrc/offline/export_gltf.hpp"
#include "lrc/offline/gltf_copy.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/morph.hpp"
#include "lrc/offline/repair.hpp"
#include "lrc/offline/validate.hpp"
#include "offline_files.hpp"
#include "ply_write.hpp"
#include "tool_cli.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

using namespace lrc::offline;

namespace {

const char* const kUsage =
    "usage: lrc-morph A B (--t T | --steps N) -o OUT [--linear] [--anchor V] [--repair]\n"
    "                 [--coherence-angle RAD] [--seconds S]\n"
    "       lrc-morph --help | --version\n"
    "  A, B       two poses with identical connectivity (OBJ, OFF, PLY, glTF/GLB)\n"
    "  --t T      one in-between at t = T (0: A, 1: B rigidly aligned to A)\n"
    "  --steps N  N in-betweens at t = k/(N-1), k = 0..N-1 (N >= 2); OUT is a pattern\n"
    "             with %d or {} for k (zero-padded to 3 digits), else _NNN is inserted\n"
    "             before the extension\n"
    "  -o OUT     output by extension, written atomically: .obj (v and f), .ply (binary\n"
    "             little-endian, positions, area-weighted normals, faces); .glb: one glTF 2.0 file\n"
    "             instead, the first in-between as the mesh, the others as morph targets,\n"
    "             with an animation \"morph\" that plays them in order (no pattern)\n"
    "             (.gltf: the same as JSON text, the buffer embedded as a base64 data: URI).\n"
    "             With --t and a glTF A (no --repair), .glb/.gltf is instead a copy of A with\n"
    "             the in-between's positions and normals, everything else carried through.\n"
    "             Any other extension is refused with exit 2.\n"
    "  --seconds S  length of that animation (default 1)\n"
    "  --linear   write the linear interpolation of positions instead (for comparison)\n"
    "  --anchor V anchor vertex (default: nearest the centroid; one-component meshes)\n"
    "  --coherence-angle RAD\n"
    "             robust weights: equations whose transition changes by theta between\n"
    "             the poses count exp(-(theta/RAD)^2) (default 0.3; 0: the paper's\n"
    "             uniform least squares; docs/morph.md)\n"
    "  --repair   repair the topology first (duplicated faces, orientation, non-manifold\n"
    "             vertices and edges), planned from A's faces and applied identically to\n"
    "             A and B, one stderr line per kind of fix; split vertices are appended,\n"
    "             so OUT then has the repaired vertex count (V in --anchor is a repaired\n"
    "             index; the first |A| vertices keep their indices)\n";

struct Args {
  std::string a, b, out;
  double t = 0;
  int steps = 0;  // 0: single --t
  bool has_t = false, linear = false, repair = false;
  long anchor = -1;
  double coherence_angle = MorphOptions{}.coherence_angle;
  double seconds = GltfMorphOptions{}.seconds;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "lrc-morph: " << message << "\n" << kUsage;
  std::exit(2);
}

double parse_double(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    usage_error(flag + " expects a finite number, got '" + s + "'");
  return v;
}

long parse_long(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0') usage_error(flag + " expects an integer, got '" + s + "'");
  return v;
}

Args parse(int argc, char** argv) {
  Args args;
  std::vector<std::string> positional;
  for (int k = 1; k < argc; ++k) {
    const std::string s = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) usage_error(s + " needs a value");
      return argv[++k];
    };
    if (s == "-h" || s == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (s == "--version") {
      std::cout << lrc::tools::version_line("lrc-morph");
      std::exit(0);
    } else if (s == "--t" || s == "-t") {
      args.t = parse_double(s, value());
      args.has_t = true;
    } else if (s == "--steps") {
      const long n = parse_long(s, value());
      if (n < 2 || n > 100000) usage_error("--steps expects 2..100000, got " + std::to_string(n));
      args.steps = static_cast<int>(n);
    } else if (s == "-o" || s == "--output") {
      args.out = value();
    } else if (s == "--linear") {
      args.linear = true;
    } else if (s == "--coherence-angle") {
      args.coherence_angle = parse_double(s, value());
      if (args.coherence_angle < 0) usage_error("--coherence-angle expects an angle >= 0 in radians");
    } else if (s == "--seconds") {
      args.seconds = parse_double(s, value());
      if (!(args.seconds > 0)) usage_error("--seconds expects a positive number");
    } else if (s == "--repair") {
      args.repair = true;
    } else if (s == "--anchor") {
      args.anchor = parse_long(s, value());
      if (args.anchor < 0) usage_error("--anchor expects a vertex index >= 0");
    } else if (s.size() > 1 && s[0] == '-') {
      usage_error("unknown option '" + s + "'");
    } else {
      positional.push_back(s);
    }
  }
  if (positional.size() != 2)
    usage_error("expected two input meshes A and B, got " + std::to_string(positional.size()));
  if (args.has_t == (args.steps > 0)) usage_error("give exactly one of --t T and --steps N");
  if (args.out.empty()) usage_error("missing -o OUT");
  // The output format comes from OUT's extension (case-insensitive), decided before any work.
  const std::string ext = lrc::tools::lower_extension(args.out);
  if (ext != "obj" && ext != "ply" && ext != "glb" && ext != "gltf")
    usage_error("-o " + args.out + ": lrc-morph writes .obj, .ply, .glb or .gltf, not " +
                (ext.empty() ? std::string("a name without extension") : "." + ext));
  args.a = positional[0];
  args.b = positional[1];
  return args;
}

// Output path of in-between k: %d or {} replaced by k (3 digits), else _NNN before
// the extension (or at the end).
std::string output_path(const std::string& pattern, int k) {
  char number[32];
  std::snprintf(number, sizeof number, "%03d", k);
  for (const std::string token : {"%d", "{}"}) {
    const size_t at = pattern.find(token);
    if (at != std::string::npos) return pattern.substr(0, at) + number + pattern.substr(at + token.size());
  }
  const size_t slash = pattern.find_last_of("/\\");
  const size_t dot = pattern.find_last_of('.');
  const size_t insert =
      dot != std::string::npos && (slash == std::string::npos || dot > slash) ? dot : pattern.size();
  return pattern.substr(0, insert) + "_" + number + pattern.substr(insert);
}

Mesh import(const std::string& path, std::vector<uint32_t>* render_to_vertex = nullptr) {
  ImportedMesh im = import_mesh_file(path);
  // The importers' warnings already start with the file name: one prefix, as lrc-bake prints them.
  for (const auto& w : im.warnings) std::cerr << "lrc-morph: warning: " << w << "\n";
  if (render_to_vertex) *render_to_vertex = std::move(im.render.render_to_vertex);
  return std::move(im.mesh);
}

// A glTF A and one in-between (--t) give a copy of A with the in-between's positions
// and normals, everything else carried through (offline/gltf_copy.hpp); per render
// vertex of A, from the welded in-between. Authored normals are turned by the
// rotation from A's area-weighted normal to the in-between's.
void write_gltf_copy(const std::string& source, const std::string& out,
                     const std::vector<uint32_t>& render_to_vertex, const Mesh& a,
                     const std::vector<Eigen::Vector3d>& x) {
  const std::vector<Eigen::Vector3d> rest_n = area_weighted_normals(a.positions, a.faces),
                                     posed_n = area_weighted_normals(x, a.faces);
  const size_t n = render_to_vertex.size();
  std::vector<float> rest(3 * n), positions(3 * n), normals(3 * n), rest_normals(3 * n);
  for (size_t r = 0; r < n; ++r)
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = render_to_vertex[r];
      rest[3 * r + size_t(c)] = float(a.positions[v][c]), positions[3 * r + size_t(c)] = float(x[v][c]);
      rest_normals[3 * r + size_t(c)] = float(rest_n[v][c]),
                           normals[3 * r + size_t(c)] = float(posed_n[v][c]);
    }
  PosedRender posed;
  posed.vertex_count = n;
  posed.rest_positions = rest.data();
  posed.positions = positions.data();
  posed.normals = normals.data();
  posed.rest_normals = rest_normals.data();
  std::vector<std::string> warnings;
  const bool binary = lrc::tools::lower_extension(out) == "glb";  // else .gltf (parse() checked)
  lrc::tools::write_file_or_throw(out, posed_gltf_copy(source, {}, posed, binary, warnings).bytes);
  for (const auto& w : warnings) std::cerr << "lrc-morph: warning: " << w << "\n";
}

// Throws Error listing the problems unless validate_mesh() accepts `mesh`; `hint`
// is appended to the message.
void check(const std::string& path, const Mesh& mesh, const std::string& hint = {}) {
  const MeshReport report = validate_mesh(mesh);
  for (const auto& w : report.warnings) std::cerr << "lrc-morph: " << path << ": warning: " << w << "\n";
  if (!report.ok()) {
    std::string message = path + " cannot be interpolated (" + std::to_string(report.problems.size()) +
                          " problem" + (report.problems.size() == 1 ? "" : "s") + "):";
    for (const auto& p : report.problems) message += "\n  " + p;
    throw Error(message + hint);
  }
}

// --repair: one plan from A's connectivity, applied to both (docs/morph.md).
void repair(const Args& args, Mesh& a, Mesh& b) {
  const auto start = std::chrono::steady_clock::now();
  MeshRepair plan;
  try {
    plan = plan_repair(a);
  } catch (const Error& e) {
    throw Error(args.a + ": " + e.what());
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  for (const auto& line : plan.actions) std::cerr << "lrc-morph: repair: " << line << "\n";
  for (const auto& line : plan.notes) std::cerr << "lrc-morph: repair: note: " << line << "\n";
  std::fprintf(stderr, "lrc-morph: repair: %s%zu -> %zu vertices, %zu -> %zu faces (planned in %.1f ms)\n",
               plan.changed() ? "" : "nothing to repair; ", a.positions.size(), plan.source_vertex.size(),
               a.faces.size(), plan.faces.size(), ms);
  try {
    b = apply_repair(plan, b);
  } catch (const Error& e) {
    throw Error(args.b + ": " + e.what() + " (the plan is made from A)");
  }
  a = apply_repair(plan, a);
}

// Every output path (one per in-between for a pattern) must differ from A and B,
// compared by device and inode: "./a.obj" or a link to A match too.
void refuse_output_over_inputs(const Args& args, int count, bool glb) {
  for (int k = 0; k < (glb ? 1 : count); ++k) {
    const std::string path = args.steps > 0 && !glb ? output_path(args.out, k) : args.out;
    for (const std::string* in : {&args.a, &args.b})
      if (lrc::tools::same_file(*in, path))
        throw Error("-o " + path + " is the input " + *in + ": refusing to overwrite it");
  }
}

// A .glb holds every in-between: refuse before computing them when the file would
// exceed GLB's 4 GiB (the poses would also take about twice that in memory).
void refuse_oversized_glb(const Args& args, const Mesh& a, int count) {
  const uint64_t bytes = gltf_morph_size_lower_bound(a.positions.size(), a.faces.size(), uint64_t(count));
  if (bytes > 0xFFFFFFFFull)
    throw Error(args.out + ": " + std::to_string(count) + " in-betweens of " +
                std::to_string(a.positions.size()) + " vertices would make a GLB of at least " +
                std::to_string(bytes) +
                " bytes, over the format's 4 GiB limit; use fewer --steps or OBJ output");
}

// One in-between as PLY: float positions, area-weighted unit normals (lrc-bake's rule), faces.
void write_ply(const std::string& path, const std::vector<Eigen::Vector3d>& x,
               const std::vector<Face>& faces) {
  const std::vector<Eigen::Vector3d> n = area_weighted_normals(x, faces);
  std::vector<float> positions(3 * x.size()), normals(3 * x.size());
  for (size_t v = 0; v < x.size(); ++v)
    for (int c = 0; c < 3; ++c)
      positions[3 * v + size_t(c)] = float(x[v][c]), normals[3 * v + size_t(c)] = float(n[v][c]);
  std::vector<uint32_t> indices;
  indices.reserve(3 * faces.size());
  for (const Face& f : faces) indices.insert(indices.end(), f.begin(), f.end());
  const std::string problem = lrc::tools::write_ply_file(path, positions.data(), normals.data(), x.size(),
                                                         indices.data(), faces.size());
  if (!problem.empty()) throw Error(problem);
}

}  // namespace

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  const Args args = parse(argc, argv);
  try {
    using clock = std::chrono::steady_clock;
    const int count = args.steps > 0 ? args.steps : 1;
    const std::string format =
        lrc::tools::lower_extension(args.out);             // obj, ply, glb or gltf (checked in parse())
    const bool glb = format == "glb" || format == "gltf";  // one glTF file for all in-betweens
    refuse_output_over_inputs(args, count, glb);
    // A glTF A, one in-between, no repair: the output is a copy of A (write_gltf_copy).
    const std::string a_format = lrc::tools::lower_extension(args.a);
    const bool copy_of_a = glb && count == 1 && !args.repair && (a_format == "glb" || a_format == "gltf");
    std::vector<uint32_t> a_render;
    Mesh a = import(args.a, &a_render);
    const std::string hint =
        "\n(--repair fixes duplicated faces, inconsistent orientation and non-manifold edges and vertices, "
        "the same way in both poses)";
    if (!args.repair) check(args.a, a, hint);
    Mesh b = import(args.b);
    if (args.repair) {
      repair(args, a, b);
      check(args.a + " (repaired)", a);
    }
    check(args.b + (args.repair ? " (repaired)" : ""), b, args.repair ? "" : hint);
    if (glb) refuse_oversized_glb(args, a, count);
    MorphOptions options;
    if (args.anchor >= 0) options.anchors = {static_cast<uint32_t>(args.anchor)};
    options.coherence_angle = args.coherence_angle;
    const auto prepare_start = clock::now();
    Morph morph(a, b, options);
    const double prepare_ms = std::chrono::duration<double, std::milli>(clock::now() - prepare_start).count();
    std::printf("prepared %zu vertices, %zu faces in %.1f ms (anchor vertex %u)\n", a.positions.size(),
                a.faces.size(), prepare_ms, morph.anchors().empty() ? 0u : morph.anchors()[0]);
    if (args.has_t && (args.t < 0 || args.t > 1))
      std::fprintf(stderr, "lrc-morph: note: t = %g extrapolates beyond A and B\n", args.t);

    std::vector<std::vector<Eigen::Vector3d>> poses;  // .glb: every in-between, written at the end
    GltfMorphOptions gltf;
    gltf.seconds = args.seconds;
    double total_ms = 0;
    for (int k = 0; k < count; ++k) {
      const double t = args.steps > 0 ? double(k) / (count - 1) : args.t;
      const auto start = clock::now();
      std::vector<Eigen::Vector3d> x = args.linear ? morph.linear(t) : morph.at(t);
      const double ms = std::chrono::duration<double, std::milli>(clock::now() - start).count();
      total_ms += ms;
      if (copy_of_a) {
        write_gltf_copy(args.a, args.out, a_render, a, x);
        std::printf(
            "in-between (t=%.3f): %.1f ms -> %s (a copy of %s with the in-between's positions and normals)\n",
            t, ms, args.out.c_str(), args.a.c_str());
        return 0;
      }
      if (glb) {
        char name[32];
        std::snprintf(name, sizeof name, "t=%.4g", t);
        gltf.names.push_back(name);
        poses.push_back(std::move(x));
        std::printf("in-between %d/%d (t=%.3f): %.1f ms\n", k + 1, count, t, ms);
        continue;
      }
      const std::string path = args.steps > 0 ? output_path(args.out, k) : args.out;
      if (format == "ply")
        write_ply(path, x, morph.faces());
      else
        lrc::tools::write_obj_file(path, x, morph.faces());
      std::printf("in-between %d/%d (t=%.3f): %.1f ms -> %s\n", k + 1, count, t, ms, path.c_str());
    }
    if (glb) {
      if (format == "gltf")
        lrc::tools::write_file_or_throw(args.out, gltf_morph_text(poses, morph.faces(), gltf));
      else
        lrc::tools::write_file_or_throw(args.out, gltf_morph_bytes(poses, morph.faces(), gltf));
      if (count == 1)
        std::printf("wrote %s: one in-between (a plain mesh)\n", args.out.c_str());
      else
        std::printf("wrote %s: %d in-betweens (%d morph target%s, animation \"morph\" of %.3g s)\n",
                    args.out.c_str(), count, count - 1, count == 2 ? "" : "s", args.seconds);
    }
    if (count > 1) std::printf("mean %.1f ms per in-between\n", total_ms / count);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "lrc-morph: error: " << e.what() << "\n";
    return 1;
  }
}
