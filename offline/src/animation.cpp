#include "lrc/offline/animation.hpp"

#include "lrc/offline/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace lrc::offline {

namespace {

size_t width_of(ChannelPath path) { return path == ChannelPath::rotation ? 4 : 3; }

// Shortest-path slerp of unit quaternions a, b (x, y, z, w), as glTF Appendix C.
void slerp(const double* a, const double* b, double u, double* out) {
  double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const double sign = dot < 0 ? -1.0 : 1.0;
  dot *= sign;
  double wa = 1 - u, wb = u;
  if (dot < 1 - 1e-12) {
    const double theta = std::acos(std::min(dot, 1.0));
    const double s = std::sin(theta);
    wa = std::sin((1 - u) * theta) / s;
    wb = std::sin(u * theta) / s;
  }
  for (int i = 0; i < 4; ++i) out[i] = wa * a[i] + sign * wb * b[i];
}

void normalize4(double* q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0)
    for (int i = 0; i < 4; ++i) q[i] /= n;
}

}  // namespace

std::vector<double> sample_channel(const AnimationChannel& c, double t) {
  const size_t w = width_of(c.path);
  const size_t keys = c.times.size();
  const bool cubic = c.interpolation == Interpolation::cubic_spline;
  const size_t stride = cubic ? 3 * w : w;  // per key: (in, value, out) or value
  const size_t value_offset = cubic ? w : 0;
  if (keys == 0 || c.values.size() != keys * stride)
    throw Error("animation channel: " + std::to_string(c.values.size()) + " values for " +
                std::to_string(keys) + " keys");
  const auto value = [&](size_t k) { return c.values.data() + k * stride + value_offset; };
  std::vector<double> out(w);
  const auto finish = [&] {
    if (c.path == ChannelPath::rotation) normalize4(out.data());
    return out;
  };
  if (t <= c.times.front() || keys == 1) {
    std::copy(value(0), value(0) + w, out.begin());
    return finish();
  }
  if (t >= c.times.back()) {
    std::copy(value(keys - 1), value(keys - 1) + w, out.begin());
    return finish();
  }
  // The last key at or before t: times[k] <= t < times[k + 1].
  const size_t k = size_t(std::upper_bound(c.times.begin(), c.times.end(), t) - c.times.begin()) - 1;
  const double t0 = c.times[k], t1 = c.times[k + 1], dt = t1 - t0;
  if (c.interpolation == Interpolation::step || !(dt > 0)) {
    std::copy(value(k), value(k) + w, out.begin());
    return finish();
  }
  const double u = (t - t0) / dt;
  if (c.interpolation == Interpolation::linear) {
    if (c.path == ChannelPath::rotation) {
      slerp(value(k), value(k + 1), u, out.data());
    } else {
      for (size_t i = 0; i < w; ++i) out[i] = (1 - u) * value(k)[i] + u * value(k + 1)[i];
    }
    return finish();
  }
  // CUBICSPLINE: p(u) = (2u^3 - 3u^2 + 1) v_k + (u^3 - 2u^2 + u) dt b_k + (-2u^3 + 3u^2) v_k+1 + (u^3 - u^2)
  // dt a_k+1, b_k the out-tangent of key k, a_k+1 the in-tangent of key k+1.
  const double u2 = u * u, u3 = u2 * u;
  const double* b = c.values.data() + k * stride + 2 * w;
  const double* a = c.values.data() + (k + 1) * stride;
  for (size_t i = 0; i < w; ++i)
    out[i] = (2 * u3 - 3 * u2 + 1) * value(k)[i] + (u3 - 2 * u2 + u) * dt * b[i] +
             (-2 * u3 + 3 * u2) * value(k + 1)[i] + (u3 - u2) * dt * a[i];
  return finish();
}

std::vector<JointTransform> sample_animation(const Skeleton& skeleton, const Animation& animation, double t) {
  std::vector<JointTransform> locals(skeleton.joints.size());
  for (size_t j = 0; j < locals.size(); ++j) locals[j] = skeleton.joints[j].rest;
  for (const AnimationChannel& c : animation.channels) {
    if (c.joint >= locals.size())
      throw Error("animation \"" + animation.name + "\": channel on joint " + std::to_string(c.joint) +
                  " (skeleton has " + std::to_string(locals.size()) + " joints)");
    const std::vector<double> v = sample_channel(c, t);
    JointTransform& local = locals[c.joint];
    if (c.path == ChannelPath::translation)
      local.translation = Eigen::Vector3d(v[0], v[1], v[2]);
    else if (c.path == ChannelPath::scale)
      local.scale = Eigen::Vector3d(v[0], v[1], v[2]);
    else
      local.rotation = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);  // Eigen: (w, x, y, z)
  }
  return locals;
}

std::vector<Eigen::Matrix4d> joint_world_matrices(const Skeleton& skeleton,
                                                  const std::vector<JointTransform>& locals) {
  if (locals.size() != skeleton.joints.size())
    throw Error("joint_world_matrices: " + std::to_string(locals.size()) + " local transforms for " +
                std::to_string(skeleton.joints.size()) + " joints");
  std::vector<Eigen::Matrix4d> world(locals.size());
  for (size_t j = 0; j < locals.size(); ++j) {
    const int32_t p = skeleton.joints[j].parent;
    world[j] = (p < 0 ? skeleton.above_roots : world[size_t(p)]) * locals[j].matrix();
  }
  return world;
}

std::vector<Eigen::Matrix4d> skinning_matrices(const Skeleton& skeleton,
                                               const std::vector<Eigen::Matrix4d>& world) {
  if (world.size() != skeleton.joints.size())
    throw Error("skinning_matrices: " + std::to_string(world.size()) + " world matrices for " +
                std::to_string(skeleton.joints.size()) + " joints");
  std::vector<Eigen::Matrix4d> out(world.size());
  for (size_t j = 0; j < world.size(); ++j) out[j] = world[j] * skeleton.joints[j].inverse_bind;
  return out;
}

std::vector<Eigen::Vector3d> linear_blend_skinning(const std::vector<Eigen::Vector3d>& bind,
                                                   const SkinWeights& weights,
                                                   const std::vector<Eigen::Matrix4d>& skinning) {
  if (weights.begin.size() != bind.size() + 1)
    throw Error("linear_blend_skinning: weights for " +
                std::to_string(weights.begin.size() ? weights.begin.size() - 1 : 0) + " vertices, " +
                std::to_string(bind.size()) + " bind positions");
  std::vector<Eigen::Vector3d> out(bind.size());
  for (size_t v = 0; v < bind.size(); ++v) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    for (uint32_t i = weights.begin[v]; i < weights.begin[v + 1]; ++i) {
      if (weights.joint[i] >= skinning.size())
        throw Error("linear_blend_skinning: vertex " + std::to_string(v) + " names joint " +
                    std::to_string(weights.joint[i]) + " (" + std::to_string(skinning.size()) +
                    " skinning matrices)");
      m += weights.weight[i] * skinning[weights.joint[i]];
    }
    out[v] = m.topLeftCorner<3, 3>() * bind[v] + m.topRightCorner<3, 1>();
  }
  return out;
}

}  // namespace lrc::offline
