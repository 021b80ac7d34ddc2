// Shape interpolation (paper Sec. 4.1; lrc-math.md §5): end points reproduce the
// inputs, in-betweens rotate instead of shrinking (the paper's bar, Fig. 11), real
// pose pairs keep their edge lengths and volume better than linear interpolation.
#include "lrc/offline/import.hpp"
#include "lrc/offline/morph.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/topology.hpp"
#include "lrc/offline/validate.hpp"
#include "support/test_support.hpp"

#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace lrc::offline;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The bar twisted about its axis (z) by an angle growing linearly with z.
Mesh twisted(const Mesh& bar, double total_angle, double length) {
  Mesh out = bar;
  for (auto& p : out.positions)
    p = Eigen::AngleAxisd(total_angle * p.z() / length, Eigen::Vector3d::UnitZ()) * p;
  return out;
}

Mesh moved(const Mesh& m, const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Mesh out = m;
  for (auto& p : out.positions) p = r * p + t;
  return out;
}

// Max distance after the best rigid alignment of x onto `target`, over the bbox diagonal.
double rigid_error(const std::vector<Eigen::Vector3d>& x, const std::vector<Eigen::Vector3d>& target) {
  const RigidTransform r = rigid_align(x, target);
  double e = 0;
  for (size_t i = 0; i < x.size(); ++i) e = std::max(e, (r(x[i]) - target[i]).norm());
  return e / bounding_box_diagonal(target);
}

std::vector<double> edge_lengths(const Topology& topo, const std::vector<Eigen::Vector3d>& x) {
  std::vector<double> l;
  for (const auto& e : topo.edges) l.push_back((x[e[0]] - x[e[1]]).norm());
  return l;
}

// Mean and max over edges of |l - ref| / ref, with ref the average of the inputs' lengths.
struct Deviation {
  double mean = 0, max = 0;
};
Deviation length_deviation(const std::vector<double>& l, const std::vector<double>& la,
                           const std::vector<double>& lb) {
  Deviation d;
  for (size_t e = 0; e < l.size(); ++e) {
    const double ref = 0.5 * (la[e] + lb[e]);
    const double rel = std::abs(l[e] - ref) / ref;
    d.mean += rel;
    d.max = std::max(d.max, rel);
  }
  d.mean /= double(l.size());
  return d;
}

double volume(const std::vector<Eigen::Vector3d>& x, const std::vector<Face>& faces) {
  double v = 0;
  for (const Face& f : faces) v += x[f[0]].dot(x[f[1]].cross(x[f[2]])) / 6;
  return v;
}

// Twist of the last ring relative to the first: the angle of the best rotation
// taking the centred first ring onto the centred last ring (vertex k onto vertex k).
double end_twist_degrees(const std::vector<Eigen::Vector3d>& x, int segments, int rings) {
  std::vector<Eigen::Vector3d> first, last;
  for (int k = 0; k < segments; ++k) first.push_back(x[k]), last.push_back(x[(rings - 1) * segments + k]);
  return Eigen::AngleAxisd(rigid_align(first, last).rotation).angle() * 180 / kPi;
}

// Mean distance of a ring's vertices from the ring's centroid.
double ring_radius(const std::vector<Eigen::Vector3d>& x, int segments, int ring) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int k = 0; k < segments; ++k) c += x[ring * segments + k];
  c /= segments;
  double r = 0;
  for (int k = 0; k < segments; ++k) r += (x[ring * segments + k] - c).norm();
  return r / segments;
}

Mesh load(const std::string& path) {
  ImportedMesh im = import_mesh_file(path);
  const MeshReport report = validate_mesh(im.mesh);
  INFO(path << ": " << (report.problems.empty() ? std::string() : report.problems.front()));
  REQUIRE(report.ok());
  return std::move(im.mesh);
}

}  // namespace

TEST_CASE("morph: t = 0 and t = 1 reproduce the inputs up to a rigid motion (procedural pairs)") {
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.2, 1, -0.4).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(1.5, -3, 0.25);
  struct Pair {
    std::string name;
    Mesh a, b;
  };
  const Mesh bar = make_bar(12, 40, 0.1, 2.0);
  const Mesh grid = make_grid(20, 16);
  Mesh bent_grid = grid;  // the open grid rolled up about the y axis (a 120-degree arc)
  for (auto& p : bent_grid.positions) {
    const double angle = p.x() * 2 * kPi / 3, radius = 1 / (2 * kPi / 3);
    p = Eigen::Vector3d(radius * std::sin(angle), p.y(), radius * (1 - std::cos(angle)) + p.z());
  }
  Mesh squashed_sphere = make_uv_sphere(16, 24);
  for (auto& p : squashed_sphere.positions) p.z() *= 0.6, p.x() += 0.2 * p.z() * p.z();
  const std::vector<Pair> pairs = {
      {"bar twisted 180 deg, moved", bar, moved(twisted(bar, kPi, 2.0), rot, shift)},
      {"grid rolled up, moved", grid, moved(bent_grid, rot, shift)},
      {"sphere squashed and sheared", make_uv_sphere(16, 24), squashed_sphere},
  };
  for (const auto& [name, a, b] : pairs) {
    Morph morph(a, b);
    const double e0 = rigid_error(morph.at(0), a.positions);
    const double e1 = rigid_error(morph.at(1), b.positions);
    MESSAGE(name << ": t = 0 error " << e0 << ", t = 1 error " << e1 << " (x bbox diagonal)");
    CHECK(e0 <= 1e-8);
    CHECK(e1 <= 1e-8);
    // Placement: t = 0 is A where it was, t = 1 is B aligned onto A.
    const auto x0 = morph.at(0);
    double placed = 0;
    for (size_t i = 0; i < x0.size(); ++i) placed = std::max(placed, (x0[i] - a.positions[i]).norm());
    CHECK(placed <= 1e-8 * bounding_box_diagonal(a.positions));
  }
}

TEST_CASE("morph: the in-between solver matches solve_reference() on the interpolated forms") {
  const Mesh bar = make_bar(10, 30, 0.1, 1.5);
  const Mesh b = twisted(bar, 2.0, 1.5);
  MorphOptions options;
  options.normalize_frames = false;  // solve_reference() with the same setting
  options.coherence_angle = 0;       // and its uniform weights (the weighted solver has its own test)
  Morph morph(bar, b, options);
  const double t = 0.4;
  const auto x = morph.at(t);
  const Encoding& enc = morph.encoding_a();
  const uint32_t anchor = morph.anchors().at(0);
  ReferenceProblem p;
  p.is_free.assign(enc.topology.vertex_count, 1);
  p.is_free[anchor] = 0;
  p.frames.assign(enc.topology.vertex_count, Eigen::Matrix3d::Identity());
  p.frames[anchor] = enc.frames[anchor];
  p.positions.assign(enc.topology.vertex_count, Eigen::Vector3d::Zero());
  solve_reference(enc.topology, morph.coords_at(t), morph.transitions_at(t), p);
  const double e = rigid_error(p.positions, x);
  MESSAGE("max difference after rigid alignment: " << e << " x bbox diagonal");
  CHECK(e <= 1e-10);
}

TEST_CASE("morph: interpolated forms keep each interior fan's angles summing to 2 pi") {
  const Mesh bar = make_bar(12, 40, 0.1, 2.0);
  Morph morph(bar, twisted(bar, kPi, 2.0));
  const Topology& topo = morph.encoding_a().topology;
  for (double t : {0.0, 0.3, 0.5, 1.0}) {
    const auto c = morph.coords_at(t);
    double worst = 0;
    for (size_t i = 0; i < topo.vertex_count; ++i) {
      if (topo.boundary[i]) continue;
      double sum = 0;
      for (uint32_t e = topo.ring_begin[i]; e < topo.ring_begin[i + 1]; ++e) {
        const uint32_t next = e + 1 < topo.ring_begin[i + 1] ? e + 1 : topo.ring_begin[i];
        sum += std::atan2(c[e].x() * c[next].y() - c[e].y() * c[next].x(),
                          c[e].x() * c[next].x() + c[e].y() * c[next].y());
      }
      worst = std::max(worst, std::abs(sum - 2 * kPi));
    }
    CHECK(worst <= 1e-9);
  }
}

TEST_CASE(
    "morph: a bar twisted 0 and 180 degrees is twisted 90 at t = 0.5, without shrinking (paper Fig. 11)") {
  const int segments = 16, rings = 41;
  const double radius = 0.1, length = 2.0;
  const Mesh a = make_bar(segments, rings, radius, length);
  const Mesh b = twisted(a, kPi, length);
  Morph morph(a, b);
  const auto x = morph.at(0.5);
  const auto lin = morph.linear(0.5);
  const Topology& topo = morph.encoding_a().topology;
  const auto la = edge_lengths(topo, a.positions), lb = edge_lengths(topo, b.positions);
  const Deviation lrc = length_deviation(edge_lengths(topo, x), la, lb);
  const Deviation linear = length_deviation(edge_lengths(topo, lin), la, lb);
  const double twist = end_twist_degrees(x, segments, rings);
  const double end_radius = ring_radius(x, segments, rings - 1),
               linear_end_radius = ring_radius(lin, segments, rings - 1);
  const double mid_radius = ring_radius(x, segments, rings / 2),
               linear_mid_radius = ring_radius(lin, segments, rings / 2);
  MESSAGE("LRC: end twist " << twist << " deg, edge length deviation mean " << lrc.mean << " max " << lrc.max
                            << ", end ring radius " << end_radius << ", middle ring radius " << mid_radius);
  MESSAGE("linear: edge length deviation mean "
          << linear.mean << " max " << linear.max << ", end ring radius " << linear_end_radius
          << ", middle ring radius " << linear_mid_radius << " (inputs: " << radius << ")");
  CHECK(std::abs(twist - 90) <= 2);
  CHECK(lrc.max <= 0.02);
  CHECK(std::abs(end_radius - radius) <= 0.02 * radius);
  CHECK(std::abs(mid_radius - radius) <= 0.02 * radius);
  // Linear interpolation of positions shrinks the rotating cross-sections. B is
  // first aligned rigidly to A (as morph.linear() does: the fair comparison), which
  // turns it by -90 degrees, so the ends are 90 degrees apart and blend to
  // cos 45 = 0.707 of the radius; unaligned, the end would collapse to the axis.
  const double first_radius = ring_radius(lin, segments, 0);
  std::vector<Eigen::Vector3d> unaligned(a.positions.size());
  for (size_t i = 0; i < unaligned.size(); ++i) unaligned[i] = 0.5 * (a.positions[i] + b.positions[i]);
  const double unaligned_end_radius = ring_radius(unaligned, segments, rings - 1);
  MESSAGE("linear: first ring radius "
          << first_radius << "; without the rigid alignment the end ring radius is " << unaligned_end_radius);
  CHECK(linear_end_radius <= 0.75 * radius);
  CHECK(first_radius <= 0.75 * radius);
  CHECK(unaligned_end_radius <= 1e-9);
  CHECK(linear.max > 0.2);
}

TEST_CASE("morph: real pose pairs keep edge lengths and volume better than linear interpolation") {
  struct Pair {
    std::string a, b;
  };
  for (const Pair& pair : {Pair{"cat-reference.obj", "cat-pose-01.obj"},
                           Pair{"cactus.off", "cactus-pose-16.ply"}, Pair{"finger-0.ply", "finger-1.ply"}}) {
    const std::string path_a = lrc::test::shared_mesh(pair.a), path_b = lrc::test::shared_mesh(pair.b);
    if (path_a.empty() || path_b.empty()) continue;
    const Mesh a = load(path_a), b = load(path_b);
    Morph morph(a, b);

    const double e0 = rigid_error(morph.at(0), a.positions), e1 = rigid_error(morph.at(1), b.positions);
    CHECK(e0 <= 1e-8);
    CHECK(e1 <= 1e-8);

    const auto x = morph.at(0.5);
    const auto lin = morph.linear(0.5);
    const Topology& topo = morph.encoding_a().topology;
    const auto la = edge_lengths(topo, a.positions), lb = edge_lengths(topo, b.positions);
    const Deviation lrc = length_deviation(edge_lengths(topo, x), la, lb);
    const Deviation linear = length_deviation(edge_lengths(topo, lin), la, lb);
    const double va = volume(a.positions, a.faces), vb = volume(b.positions, b.faces);
    const double v_ref = 0.5 * (va + vb);
    const double v_lrc = volume(x, a.faces) / v_ref - 1, v_linear = volume(lin, a.faces) / v_ref - 1;
    MESSAGE(pair.a << " -> " << pair.b << " (" << a.positions.size() << " vertices): t=0/1 error " << e0
                   << " / " << e1 << "; at t = 0.5 edge length deviation mean LRC " << lrc.mean
                   << " vs linear " << linear.mean << " (max " << lrc.max << " vs " << linear.max
                   << "); volume vs inputs' average LRC " << v_lrc * 100 << "% vs linear " << v_linear * 100
                   << "%");
    CHECK(lrc.mean <= 0.5 * linear.mean);
    CHECK(std::abs(v_lrc) <= 0.03);
  }
}

TEST_CASE("morph: coherence weights keep a crumpled pose from inflating the in-between (cat-pose-01)") {
  // cat-pose-01 (a deformation-transfer output) is crumpled where the legs meet the
  // body. With the paper's uniform least squares the disagreeing transitions there
  // bend the smooth parts and the in-between grows by about 8% in volume; with the
  // coherence weights (the default) the volume stays near the inputs' at every t.
  const std::string path_a = lrc::test::shared_mesh("cat-reference.obj"),
                    path_b = lrc::test::shared_mesh("cat-pose-01.obj");
  if (path_a.empty() || path_b.empty()) return;
  const Mesh a = load(path_a), b = load(path_b);
  const double va = volume(a.positions, a.faces), vb = volume(b.positions, b.faces);
  MorphOptions uniform;
  uniform.coherence_angle = 0;
  Morph weighted_morph(a, b), uniform_morph(a, b, uniform);
  double worst_weighted = 0, worst_uniform = 0;
  for (double t : {0.25, 0.5, 0.75}) {
    const double v_ref = (1 - t) * va + t * vb;
    worst_weighted = std::max(worst_weighted, std::abs(volume(weighted_morph.at(t), a.faces) / v_ref - 1));
    worst_uniform = std::max(worst_uniform, std::abs(volume(uniform_morph.at(t), a.faces) / v_ref - 1));
  }
  MESSAGE("cat: worst volume change over t = 0.25, 0.5, 0.75: weighted "
          << worst_weighted * 100 << "%, uniform " << worst_uniform * 100 << "%");
  CHECK(worst_weighted <= 0.03);
  CHECK(worst_uniform > 0.05);  // the weights are what fixes it
  CHECK(rigid_error(uniform_morph.at(1), b.positions) <= 1e-8);
}

TEST_CASE("morph: different connectivity is an Error that says so") {
  const Mesh a = make_bar(8, 10, 0.1, 1.0);
  auto message_of = [&](const Mesh& b) -> std::string {
    try {
      Morph m(a, b);
    } catch (const Error& e) {
      return e.what();
    }
    return {};
  };
  const std::string other_count = message_of(make_bar(8, 11, 0.1, 1.0));
  Mesh flipped = a;
  std::swap(flipped.faces[5][1], flipped.faces[5][2]);
  const std::string other_faces = message_of(flipped);
  MESSAGE(other_count);
  MESSAGE(other_faces);
  CHECK(other_count.find("different connectivity") != std::string::npos);
  CHECK(other_faces.find("different connectivity") != std::string::npos);
  CHECK(other_faces.find("face 5") != std::string::npos);
}

TEST_CASE("morph: multiple components each get an anchor and follow the linear blend's placement") {
  Mesh a = make_bar(8, 12, 0.1, 1.0);
  const Mesh second = make_uv_sphere(8, 10, 0.3);
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  for (const auto& p : second.positions) a.positions.push_back(p + Eigen::Vector3d(2, 0, 0));
  for (const Face& f : second.faces) a.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  Mesh b = a;
  for (size_t i = 0; i < offset; ++i)
    b.positions[i] =
        Eigen::AngleAxisd(kPi / 2 * b.positions[i].z(), Eigen::Vector3d::UnitZ()) * b.positions[i];
  Morph morph(a, b);
  CHECK(morph.anchors().size() == 2);
  CHECK(rigid_error(morph.at(0), a.positions) <= 1e-8);
  CHECK(rigid_error(morph.at(1), b.positions) <= 1e-8);
  const auto x = morph.at(0.5);
  const auto lin = morph.linear(0.5);
  // The sphere does not change shape (the global alignment only moves it rigidly),
  // so its in-between is the sphere itself up to a rigid motion.
  std::vector<Eigen::Vector3d> sphere_x(x.begin() + offset, x.end()),
      sphere_a(a.positions.begin() + offset, a.positions.end());
  CHECK(rigid_error(sphere_x, sphere_a) <= 1e-9);
  // Each component is placed onto the linear blend: the sphere's centroid matches it.
  Eigen::Vector3d cx = Eigen::Vector3d::Zero(), cl = Eigen::Vector3d::Zero();
  for (size_t i = offset; i < x.size(); ++i) cx += x[i], cl += lin[i];
  CHECK((cx - cl).norm() / double(x.size() - offset) <= 1e-12);
}
