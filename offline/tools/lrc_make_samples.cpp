// lrc-make-samples OUTDIR: writes the project's own procedural sample characters
// as OBJ meshes plus lrc-bake ROI specs (no third-party mesh involved):
//   creature.obj/.json  an octopus-like creature: body, eyes, six tentacles, a nodding head top
//   cactus.obj/.json    a ribbed saguaro: column with a swaying top, two arms
//   figure.obj/.json    a simple figure: torso, neck+head, two arms, two legs
//   bar_straight.obj    a capped flat bar, straight and upright    } a pose pair with identical
//   bar_bent.obj        the same bar bent 180 degrees and twisted  } connectivity, for lrc-morph
//                       180 degrees along its length (the demo's "morph" scene)
//   arm.obj, arm.lrc    a skinned arm (shoulder, elbow, wrist; procedural.hpp's
//                       make_skinned_arm), baked with its skeleton and skin weights:
//                       its rig is not expressible in OBJ + JSON, so it is baked here
//
// Every character is a set of closed, manifold, CCW-outward components (swept
// tubes with rounded caps). A limb tube starts inside the body it hangs from, so
// it looks attached; its ROI region is the part of the tube outside the body, whose
// first ring is the fixed boundary (its neighbours outside the region stay at rest),
// and its handle is the tip. Each handle's pivot is the limb root, so a rotation
// about the pivot bends the limb. Before writing anything the program checks each
// mesh with validate_mesh (manifold, consistently oriented, no zero-area face),
// requires it closed with positive volume, and resolves each spec with the baker's own
// parse_roi_spec / classify_roi (disjoint ROIs, a fixed boundary, anchored free vertices).
//
// Offline tool (it was demo/make_samples.cpp): offline's Mesh, validate_mesh, and the
// one atomic writer. The arithmetic below is written component by component, in the
// order the original used, so the samples (and the assets baked from them) stay
// byte-identical; do not replace dot/cross/length with Eigen's reductions casually.
#include "atomic_file.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/topology.hpp"
#include "lrc/offline/validate.hpp"
#include "tool_cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace {

using lrc::offline::Face;
using lrc::offline::Mesh;  // faces CCW seen from outside
using Vec3 = Eigen::Vector3d;
double dot(const Vec3& a, const Vec3& b) { return a.x() * b.x() + a.y() * b.y() + a.z() * b.z(); }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(), a.x() * b.y() - a.y() * b.x()};
}
double length(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 normalize(const Vec3& a) { return a * (1.0 / length(a)); }

constexpr double kPi = 3.14159265358979323846;

// A tube swept along a dense polyline; per-vertex arc length for selections.
struct Tube {
  uint32_t first = 0, end = 0;  // vertex range in the mesh
  std::vector<double> arc;      // arc length of each vertex (index - first)
  double length = 0;
  std::vector<Vec3> line;  // centreline samples
  std::vector<double> line_arc;
  Vec3 at(double s) const {
    for (size_t i = 1; i < line.size(); ++i)
      if (line_arc[i] >= s || i + 1 == line.size()) {
        double seg = line_arc[i] - line_arc[i - 1];
        double u = seg > 0 ? (s - line_arc[i - 1]) / seg : 0;
        u = u < 0 ? 0 : (u > 1 ? 1 : u);
        return line[i - 1] + (line[i] - line[i - 1]) * u;
      }
    return line.back();
  }
};

struct TubeParams {
  std::vector<Vec3> line;                  // centreline, dense
  std::function<double(double u)> radius;  // u = arc / length in [0, 1], before capping
  int ring_size = 16;
  int ribs = 0;  // radial ribs (cactus)
  double rib_amplitude = 0;
};

// A straight centreline (built by push_back: GCC 12 warns falsely on vector = {a, b}).
std::vector<Vec3> straight(Vec3 a, Vec3 b) {
  std::vector<Vec3> line;
  line.push_back(a);
  line.push_back(b);
  return line;
}

// Cubic Bezier chain sampled densely: points = p0, c0, c1, p1, c2, c3, p2, ...
std::vector<Vec3> bezier(const std::vector<Vec3>& points, int samples_per_segment = 64) {
  std::vector<Vec3> out;
  for (size_t k = 0; k + 3 < points.size(); k += 3) {
    for (int i = (k == 0 ? 0 : 1); i <= samples_per_segment; ++i) {
      double t = double(i) / samples_per_segment, s = 1 - t;
      out.push_back(points[k] * (s * s * s) + points[k + 1] * (3 * s * s * t) +
                    points[k + 2] * (3 * s * t * t) + points[k + 3] * (t * t * t));
    }
  }
  return out;
}

// Rings with parallel-transported frames; hemispherical caps (sampled by angle so
// the triangles near the poles stay well shaped) closed by pole vertices.
Tube add_tube(Mesh& mesh, const TubeParams& p) {
  Tube tube;
  tube.line = p.line;
  tube.line_arc.push_back(0);
  for (size_t i = 1; i < p.line.size(); ++i)
    tube.line_arc.push_back(tube.line_arc.back() + length(p.line[i] - p.line[i - 1]));
  double L = tube.length = tube.line_arc.back();
  auto base = [&](double s) { return p.radius(s / L); };
  double c0 = base(0), c1 = base(L);
  int m = p.ring_size;
  // Ring arc positions: start cap by angle, body adaptively (spacing ~ circumference / m), end cap by angle.
  std::vector<double> rings;
  int cap_rings = m / 4 > 2 ? m / 4 : 2;
  for (int i = 1; i < cap_rings; ++i) rings.push_back(c0 * (1 - std::cos(0.5 * kPi * i / cap_rings)));
  double s = c0, body_end = L - c1;
  std::vector<double> body;
  while (s < body_end) {
    body.push_back(s);
    s += 2 * kPi * base(s) / m;
  }
  // Stretch the body samples so the last lands exactly on body_end.
  if (body.size() >= 2) {
    double scale = (body_end - c0) / (body.back() - c0);
    for (double& b : body) b = c0 + (b - c0) * scale;
  } else {
    body = {0.5 * (c0 + body_end)};
  }
  rings.insert(rings.end(), body.begin(), body.end());
  for (int i = cap_rings - 1; i >= 1; --i)
    rings.push_back(L - c1 * (1 - std::cos(0.5 * kPi * i / cap_rings)));

  auto radius_at = [&](double a) {
    double r = base(a);
    if (a < c0) r *= std::sqrt(std::max(0.0, 1 - (c0 - a) * (c0 - a) / (c0 * c0)));
    if (a > L - c1) r *= std::sqrt(std::max(0.0, 1 - (a - (L - c1)) * (a - (L - c1)) / (c1 * c1)));
    return r;
  };
  auto tangent_at = [&](double a) {
    double h = 1e-3 * L;
    double a0 = a - h < 0 ? 0 : a - h, a1 = a + h > L ? L : a + h;
    return normalize(tube.at(a1) - tube.at(a0));
  };

  tube.first = uint32_t(mesh.positions.size());
  uint32_t start_pole = uint32_t(mesh.positions.size());
  mesh.positions.push_back(tube.at(0));
  tube.arc.push_back(0);
  Vec3 t0 = tangent_at(0);
  Vec3 helper = std::fabs(t0.y()) < 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
  Vec3 n = normalize(cross(helper, t0));
  uint32_t first_ring = uint32_t(mesh.positions.size());
  for (double a : rings) {
    Vec3 t = tangent_at(a);
    n = normalize(n - t * dot(n, t));  // parallel transport
    Vec3 b = cross(t, n);              // (t, n, b) right-handed: n x b = t
    Vec3 c = tube.at(a);
    double r = radius_at(a);
    for (int j = 0; j < m; ++j) {
      double ang = 2 * kPi * j / m;
      double rr = r * (1 + p.rib_amplitude * std::cos(p.ribs * ang));
      mesh.positions.push_back(c + n * (rr * std::cos(ang)) + b * (rr * std::sin(ang)));
      tube.arc.push_back(a);
    }
  }
  uint32_t end_pole = uint32_t(mesh.positions.size());
  mesh.positions.push_back(tube.at(L));
  tube.arc.push_back(L);
  tube.end = uint32_t(mesh.positions.size());

  // Quad (a, b, c, d) between ring i (a, b) and ring i+1 (d, c): (b - a) x (c - b) = ring dir x tangent =
  // outward.
  uint32_t ring_count = uint32_t(rings.size());
  auto v = [&](uint32_t ring, int j) { return first_ring + ring * m + uint32_t((j % m + m) % m); };
  for (int j = 0; j < m; ++j) mesh.faces.push_back({start_pole, v(0, j + 1), v(0, j)});
  for (uint32_t i = 0; i + 1 < ring_count; ++i)
    for (int j = 0; j < m; ++j) {
      uint32_t a = v(i, j), b = v(i, j + 1), c = v(i + 1, j + 1), d = v(i + 1, j);
      mesh.faces.push_back({a, b, c});
      mesh.faces.push_back({a, c, d});
    }
  for (int j = 0; j < m; ++j)
    mesh.faces.push_back({v(ring_count - 1, j), v(ring_count - 1, j + 1), end_pole});
  return tube;
}

// Sphere = a straight tube whose caps meet.
Tube add_sphere(Mesh& mesh, Vec3 centre, double r, Vec3 axis, int ring_size) {
  Vec3 a = normalize(axis) * r;
  TubeParams p;
  p.line = straight(centre - a, centre + a);
  p.radius = [r](double) { return r; };
  p.ring_size = ring_size;
  return add_tube(mesh, p);
}

struct Handle {
  std::string name;
  std::vector<uint32_t> vertices;
  Vec3 pivot;
};
struct Roi {
  std::string name;
  std::vector<uint32_t> region;
  std::vector<Handle> handles;
};

// A limb ROI: the tube part beyond `root_arc` (outside the body), handle = the last `tip` length.
Roi limb_roi(const std::string& name, const Tube& tube, double root_arc, double tip,
             const std::string& handle_name) {
  Roi roi;
  roi.name = name;
  Handle h;
  h.name = handle_name;
  h.pivot = tube.at(root_arc);
  for (uint32_t i = tube.first; i < tube.end; ++i) {
    double a = tube.arc[i - tube.first];
    if (a >= root_arc) roi.region.push_back(i);
    if (a >= tube.length - tip) h.vertices.push_back(i);
  }
  roi.handles.push_back(h);
  return roi;
}

// The part of a vertical tube above `region_y` (pivot on the axis there); the handle
// is everything above `handle_y`.
Roi cap_roi(const std::string& name, const std::string& handle_name, const Mesh& mesh, const Tube& tube,
            double region_y, double handle_y) {
  Roi roi;
  roi.name = name;
  Handle h;
  h.name = handle_name;
  h.pivot = {0, region_y, 0};
  for (uint32_t i = tube.first; i < tube.end; ++i) {
    const double y = mesh.positions[i].y();
    if (y > region_y) roi.region.push_back(i);
    if (y > handle_y) h.vertices.push_back(i);
  }
  roi.handles.push_back(h);
  return roi;
}

// First arc length where the tube's surface clears the body (signed distance > margin).
double clear_arc(const Tube& tube, const std::function<double(double)>& radius_u,
                 const std::function<double(Vec3)>& body_sdf, double margin) {
  for (double s = 0; s < tube.length; s += 0.002)
    if (body_sdf(tube.at(s)) > radius_u(s / tube.length) + margin) return s;
  return tube.length * 0.3;
}

double capsule_sdf(Vec3 p, Vec3 a, Vec3 b, double r) {
  Vec3 ab = b - a;
  double t = dot(p - a, ab) / dot(ab, ab);
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return length(p - (a + ab * t)) - r;
}

double smoothstep(double e0, double e1, double x) {
  double t = (x - e0) / (e1 - e0);
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return t * t * (3 - 2 * t);
}

struct Character {
  std::string name;
  Mesh mesh;
  std::vector<Roi> rois;
};

// (a) Octopus-like creature: tentacles curl out from under the body; the head top nods.
Character make_creature() {
  Character c;
  c.name = "creature";
  Vec3 body_a{0, 0.75, 0}, body_b{0, 1.2, 0};
  double body_r = 0.5;
  TubeParams body;
  body.line = straight(body_a - Vec3{0, body_r, 0}, body_b + Vec3{0, body_r, 0});
  body.radius = [](double u) { return 0.5 - 0.06 * u; };
  body.ring_size = 40;
  Tube body_tube = add_tube(c.mesh, body);
  auto body_sdf = [&](Vec3 p) { return capsule_sdf(p, body_a, body_b, body_r); };
  // Eyes: two spheres poking out of the front (+z) below the head ROI.
  for (int side = -1; side <= 1; side += 2) {
    Vec3 centre{0.2 * side, 1.0, 0.43};
    add_sphere(c.mesh, centre, 0.12, Vec3{0, 0, 1}, 16);
  }
  // Head top: region above y = 1.2, handle = the dome cap.
  c.rois.push_back(cap_roi("head", "top", c.mesh, body_tube, 1.15, 1.6));
  const int tentacles = 6;
  for (int k = 0; k < tentacles; ++k) {
    double phi = 2 * kPi * (k + 0.5) / tentacles;
    Vec3 d{std::cos(phi), 0, std::sin(phi)};
    TubeParams t;
    t.line = bezier({d * 0.15 + Vec3{0, 0.6, 0}, d * 0.55 + Vec3{0, 0.25, 0}, d * 0.9 + Vec3{0, 0.02, 0},
                     d * 1.25 + Vec3{0, 0.12, 0}, d * 1.55 + Vec3{0, 0.2, 0}, d * 1.6 + Vec3{0, 0.45, 0},
                     d * 1.4 + Vec3{0, 0.5, 0}});
    t.radius = [](double u) { return 0.13 - 0.085 * u; };
    t.ring_size = 16;
    Tube tube = add_tube(c.mesh, t);
    double root = clear_arc(tube, t.radius, body_sdf, 0.02);
    c.rois.push_back(limb_roi("tentacle" + std::to_string(k), tube, root, 0.25, "tip"));
  }
  return c;
}

// (b) Ribbed saguaro cactus: two arms; the column top sways above the arms.
Character make_cactus() {
  Character c;
  c.name = "cactus";
  TubeParams column;
  column.line = straight({0, -0.1, 0}, {0, 2.3, 0});
  column.radius = [](double u) { return 0.3 - 0.03 * u; };
  column.ring_size = 48;
  column.ribs = 12;
  column.rib_amplitude = 0.06;
  Tube column_tube = add_tube(c.mesh, column);
  auto body_sdf = [](Vec3 p) { return capsule_sdf(p, {0, 0.2, 0}, {0, 2.0, 0}, 0.28); };
  c.rois.push_back(cap_roi("top", "crown", c.mesh, column_tube, 1.45, 2.05));
  struct ArmDef {
    const char* name;
    double angle, height, out, rise;
  };
  const ArmDef arms[2] = {{"arm_right", 0.25, 0.75, 0.75, 0.75}, {"arm_left", kPi + 0.35, 1.05, 0.6, 0.55}};
  for (const ArmDef& a : arms) {
    Vec3 d{std::cos(a.angle), 0, std::sin(a.angle)};
    Vec3 up{0, 1, 0};
    TubeParams t;
    Vec3 p0 = d * 0.05 + up * a.height;
    Vec3 corner = d * a.out + up * a.height;
    t.line = bezier({p0, d * 0.4 + up * a.height, corner - d * 0.05, corner + up * 0.25, corner + up * 0.4,
                     corner + up * (a.rise * 0.7), corner + up * a.rise});
    t.radius = [](double u) { return 0.15 - 0.02 * u; };
    t.ring_size = 32;
    t.ribs = 8;
    t.rib_amplitude = 0.07;
    Tube tube = add_tube(c.mesh, t);
    double root = clear_arc(tube, t.radius, body_sdf, 0.03);
    c.rois.push_back(limb_roi(a.name, tube, root, 0.25, "tip"));
  }
  return c;
}

// (c) Simple figure: torso, neck + head, arms (A-pose), legs.
Character make_figure() {
  Character c;
  c.name = "figure";
  Vec3 torso_a{0, 1.0, 0}, torso_b{0, 1.4, 0};
  double torso_r = 0.2;
  TubeParams torso;
  torso.line = straight(torso_a - Vec3{0, torso_r, 0}, torso_b + Vec3{0, torso_r, 0});
  torso.radius = [](double u) { return 0.19 + 0.03 * u; };
  torso.ring_size = 32;
  add_tube(c.mesh, torso);
  auto body_sdf = [&](Vec3 p) { return capsule_sdf(p, torso_a, torso_b, torso_r); };
  {
    TubeParams head;
    head.line = straight({0, 1.45, 0}, {0, 2.02, 0});
    head.radius = [](double u) {
      double s = u * 0.57;
      return 0.06 + (0.15 - 0.06) * smoothstep(0.17, 0.31, s);
    };
    head.ring_size = 24;
    Tube tube = add_tube(c.mesh, head);
    Roi roi = limb_roi("head", tube, 0.17, 0.2, "crown");
    roi.handles[0].pivot = {0, 1.62, 0};
    c.rois.push_back(roi);
  }
  for (int side = -1; side <= 1; side += 2) {
    double x = side;
    TubeParams arm;
    arm.line = bezier({{0.08 * x, 1.5, 0},
                       {0.35 * x, 1.52, 0},
                       {0.5 * x, 1.35, 0.02},
                       {0.6 * x, 1.12, 0.06},
                       {0.66 * x, 1.0, 0.08},
                       {0.7 * x, 0.9, 0.08},
                       {0.72 * x, 0.82, 0.08}});
    arm.radius = [](double u) { return 0.07 - 0.02 * u; };
    arm.ring_size = 16;
    Tube tube = add_tube(c.mesh, arm);
    double root = clear_arc(tube, arm.radius, body_sdf, 0.0);
    c.rois.push_back(limb_roi(side < 0 ? "arm_left" : "arm_right", tube, root, 0.15, "hand"));
  }
  for (int side = -1; side <= 1; side += 2) {
    double x = side;
    TubeParams leg;
    leg.line =
        bezier({{0.1 * x, 0.95, 0}, {0.11 * x, 0.6, 0}, {0.12 * x, 0.35, 0.02}, {0.12 * x, 0.05, 0.0}});
    leg.radius = [](double u) { return 0.09 - 0.025 * u; };
    leg.ring_size = 16;
    Tube tube = add_tube(c.mesh, leg);
    double root = clear_arc(tube, leg.radius, body_sdf, 0.0);
    c.rois.push_back(limb_roi(side < 0 ? "leg_left" : "leg_right", tube, root, 0.15, "foot"));
  }
  return c;
}

// (d) A morph pair: a flat capped bar (cross-section 3:1, wide along z), upright on
// the floor, and the same vertices bent into a half circle in the xy plane and
// twisted about the bar axis, both analytic (identical connectivity by construction).
constexpr double kBarLength = 3.0, kBarRadius = 0.2;
constexpr double kBarBend = kPi;       // total bend angle along the bar
constexpr double kBarTwist = 2 * kPi;  // total twist angle along the bar (ends turn by +-180 degrees)

Character make_bar_straight() {
  Character c;
  c.name = "bar_straight";
  TubeParams bar;
  bar.line = straight({0, -0.5 * kBarLength, 0}, {0, 0.5 * kBarLength, 0});
  bar.radius = [](double) { return kBarRadius; };
  bar.ring_size = 32;
  bar.ribs = 2;  // r (1 + 0.5 cos 2a): half widths 0.3 along z, 0.1 along x
  bar.rib_amplitude = 0.5;
  add_tube(c.mesh, bar);
  return c;
}

// Arc length s = y (centred), offset x: twist (x, z) by kBarTwist * s / L about the
// axis, then wrap onto a circle of radius R = L / kBarBend about the z axis through
// (R, 0, 0): the centreline stays unit speed and the cross-sections stay rigid.
Character make_bar_bent(const Character& straight_bar) {
  Character c = straight_bar;
  c.name = "bar_bent";
  const double R = kBarLength / kBarBend;
  for (Vec3& p : c.mesh.positions) {
    double s = p.y(), tau = kBarTwist * s / kBarLength;
    double x = p.x() * std::cos(tau) - p.z() * std::sin(tau),
           z = p.x() * std::sin(tau) + p.z() * std::cos(tau);
    double a = s / R;
    p = {R - (R - x) * std::cos(a), (R - x) * std::sin(a), z};
  }
  return c;
}

// Lifts a mesh so its lowest vertex is at y = 0.
void stand_on_floor(Character& c) {
  double lo = 1e30;
  for (const Vec3& p : c.mesh.positions) lo = std::min(lo, p.y());
  for (Vec3& p : c.mesh.positions) p.y() -= lo;
}

// Closed (no boundary edge), manifold and consistently oriented (validate_mesh), with
// positive volume (outward orientation). Returns "" or the first problem.
std::string mesh_problem(const Character& c) {
  const lrc::offline::MeshReport report = lrc::offline::validate_mesh(c.mesh);
  if (!report.ok()) return report.problems.front();
  if (report.boundary_edges)
    return std::to_string(report.boundary_edges) + " boundary edges (the sample must be closed)";
  double volume = 0;
  for (const Face& f : c.mesh.faces)
    volume += dot(c.mesh.positions[f[0]], cross(c.mesh.positions[f[1]], c.mesh.positions[f[2]])) / 6.0;
  if (volume <= 0) return "negative volume (inward orientation)";
  return "";
}

// The spec as lrc-bake will read it: parse_roi_spec (disjoint ROIs, valid selections)
// and classify_roi (free vertices anchored), and every ROI has a fixed boundary.
std::string spec_problem(const Character& c, const std::string& spec) {
  try {
    const lrc::offline::Topology topology = lrc::offline::build_topology(c.mesh);
    for (const lrc::offline::RoiSpec& roi :
         lrc::offline::parse_roi_spec(spec, c.mesh, topology, c.name + ".json"))
      if (lrc::offline::classify_roi(roi, c.mesh, topology).fixed_count == 0)
        return "ROI " + roi.name + " has no fixed boundary";
  } catch (const lrc::offline::Error& e) {
    return e.what();
  }
  return "";
}

std::string obj_text(const Character& c) {
  std::string s = "# lrc procedural sample '" + c.name + "' (lrc-make-samples)\n";
  char line[128];
  for (const Vec3& p : c.mesh.positions) {
    std::snprintf(line, sizeof line, "v %.6f %.6f %.6f\n", p.x(), p.y(), p.z());
    s += line;
  }
  for (const Face& f : c.mesh.faces) {
    std::snprintf(line, sizeof line, "f %u %u %u\n", f[0] + 1, f[1] + 1, f[2] + 1);
    s += line;
  }
  return s;
}

std::string indices_json(const std::vector<uint32_t>& v) {
  std::string s = "{\"indices\": [";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
  return s + "]}";
}

std::string spec_json(const Character& c) {
  std::string s = "{\n  \"rois\": [\n";
  char pivot[128];
  for (size_t r = 0; r < c.rois.size(); ++r) {
    const Roi& roi = c.rois[r];
    s += "    {\"name\": \"" + roi.name + "\",\n     \"region\": " + indices_json(roi.region) +
         ",\n     \"handles\": [";
    for (size_t h = 0; h < roi.handles.size(); ++h) {
      const Handle& hd = roi.handles[h];
      std::snprintf(pivot, sizeof pivot, "[%.6f, %.6f, %.6f]", hd.pivot.x(), hd.pivot.y(), hd.pivot.z());
      s += std::string(h ? ", " : "") + "{\"name\": \"" + hd.name +
           "\", \"select\": " + indices_json(hd.vertices) + ", \"pivot\": " + pivot + "}";
    }
    s += std::string("]}") + (r + 1 < c.rois.size() ? "," : "") + "\n";
  }
  return s + "  ]\n}\n";
}

// Writes `text` to `path` atomically; false (with a message) on failure.
bool write_text(const std::string& path, const std::string& text) {
  const std::string problem = lrc::tools::write_file_atomically(path, text.data(), text.size());
  if (!problem.empty()) std::fprintf(stderr, "lrc-make-samples: %s\n", problem.c_str());
  return problem.empty();
}

bool refuse(const Character& c, const std::string& problem) {
  std::fprintf(stderr, "lrc-make-samples: %s: %s\n", c.name.c_str(), problem.c_str());
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const char* const usage = "usage: lrc-make-samples OUTDIR | --help | --version\n";
  if (argc == 2 && (!std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")))
    return std::fputs(usage, stdout), 0;
  if (argc == 2 && !std::strcmp(argv[1], "--version"))
    return std::fputs(lrc::tools::version_line("lrc-make-samples").c_str(), stdout), 0;
  if (argc != 2 || argv[1][0] == '-') {
    std::fprintf(stderr, "%s", usage);
    return 2;
  }
  std::string dir = argv[1];
  Character characters[] = {make_creature(), make_cactus(), make_figure()};
  for (const Character& c : characters) {
    const std::string spec = spec_json(c);
    std::string problem = mesh_problem(c);
    if (problem.empty()) problem = spec_problem(c, spec);
    if (!problem.empty()) return refuse(c, problem), 1;
    std::string base = dir + "/" + c.name;
    if (!write_text(base + ".obj", obj_text(c)) || !write_text(base + ".json", spec)) return 1;
    size_t handles = 0;
    for (const Roi& r : c.rois) handles += r.handles.size();
    std::printf("%s: %zu vertices, %zu triangles, %zu ROIs, %zu handles\n", c.name.c_str(),
                c.mesh.positions.size(), c.mesh.faces.size(), c.rois.size(), handles);
  }
  // The morph pair: OBJ only (no ROI spec), same vertex order and faces.
  Character bar_straight = make_bar_straight();
  Character bar_bent = make_bar_bent(bar_straight);
  stand_on_floor(bar_straight);
  stand_on_floor(bar_bent);
  for (const Character* c : {&bar_straight, &bar_bent}) {
    const std::string problem = mesh_problem(*c);
    if (!problem.empty()) return refuse(*c, problem), 1;
    if (!write_text(dir + "/" + c->name + ".obj", obj_text(*c))) return 1;
    std::printf("%s: %zu vertices, %zu triangles (morph pose)\n", c->name.c_str(), c->mesh.positions.size(),
                c->mesh.faces.size());
  }
  // The skinned sample, baked with its rig (the runtime's skeleton API drives it).
  try {
    const lrc::offline::SkinnedSample arm = lrc::offline::make_skinned_arm();
    Character arm_character;
    arm_character.name = "arm";
    arm_character.mesh = arm.mesh;
    const std::string problem = mesh_problem(arm_character);
    if (!problem.empty()) return refuse(arm_character, problem), 1;
    lrc::offline::BakeOptions options;
    options.rig = &arm.rig;
    const lrc::offline::BakeResult baked =
        lrc::offline::bake_asset(arm.mesh, {}, lrc::offline::build_topology(arm.mesh), arm.rois, options);
    if (!write_text(dir + "/arm.obj", obj_text(arm_character))) return 1;
    const std::string written =
        lrc::tools::write_file_atomically(dir + "/arm.lrc", baked.bytes.data(), baked.bytes.size());
    if (!written.empty()) return refuse(arm_character, written), 1;
    std::printf("arm: %zu vertices, %zu triangles, %zu joints, %zu handles (skinned, arm.lrc)\n",
                arm.mesh.positions.size(), arm.mesh.faces.size(), arm.rig.skeleton.joints.size(),
                arm.rois[0].handles.size());
  } catch (const lrc::offline::Error& e) {
    std::fprintf(stderr, "lrc-make-samples: arm: %s\n", e.what());
    return 1;
  }
  return 0;
}
