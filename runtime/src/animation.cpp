// Animation clips (lrc/animation.hpp): the load-time check of the ANIM section and
// the allocation-free sampler.
#include "lrc/animation.hpp"

#include "asset_impl.hpp"
#include "skeleton_math.hpp"

#include <cmath>
#include <cstring>

namespace lrc {

namespace {

using format::ChannelRecord;
using format::ClipRecord;

constexpr uint32_t kMaxClips = 4096;  // clip names are compared pairwise

uint32_t components(uint32_t path) { return path == uint32_t(format::ChannelPath::rotation) ? 4 : 3; }
uint32_t values_per_key(const ChannelRecord& c) {
  return components(c.path) * (c.interpolation == uint32_t(format::Interpolation::cubic_spline) ? 3 : 1);
}

bool name_ok(const char (&name)[format::kNameCapacity]) {
  return std::memchr(name, 0, format::kNameCapacity) != nullptr && name[0] != 0;
}

// One channel: on a joint, a known path and interpolation, keys and values where
// the running cursors say, times finite, non-negative, increasing and within the
// clip's duration, values finite within 1e7, rotation keys not near zero, scale
// keys (the values; cubic tangents may be anything within 1e7) in the rest scales'
// range (kMinJointScale, kMaxJointScale], so a key of 0 is refused here, not at
// every sample.
bool channel_ok(const Asset& a, const ChannelRecord& c, const ClipRecord& clip, uint64_t& keys,
                uint64_t& values) {
  const format::AnimationHeader& h = *a.animation;
  if (c.joint >= a.joint_count || c.path > 2 || c.interpolation > 2 || c.key_count == 0) return false;
  if (c.key_begin != keys || c.value_begin != values) return false;
  const uint64_t n_values = uint64_t(c.key_count) * values_per_key(c);
  if (keys + c.key_count > h.key_count || values + n_values > h.value_count) return false;
  const double* t = a.key_times + c.key_begin;
  for (uint32_t k = 0; k < c.key_count; ++k)
    if (!(t[k] >= 0 && t[k] <= clip.duration) || (k && !(t[k] > t[k - 1]))) return false;
  const double* v = a.key_values + c.value_begin;
  for (uint64_t k = 0; k < n_values; ++k)
    if (!(std::fabs(v[k]) <= 1e7)) return false;
  const uint32_t stride = values_per_key(c),
                 at = c.interpolation == uint32_t(format::Interpolation::cubic_spline) ? components(c.path)
                                                                                       : 0;
  if (c.path == uint32_t(format::ChannelPath::rotation)) {
    for (uint32_t k = 0; k < c.key_count; ++k) {
      const double* q = v + size_t(k) * stride + at;
      if (!(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 1e-12)) return false;
    }
  } else if (c.path == uint32_t(format::ChannelPath::scale)) {
    for (uint32_t k = 0; k < c.key_count; ++k)
      for (uint32_t i = 0; i < 3; ++i) {
        const double s = v[size_t(k) * stride + at + i];
        if (!(s > detail::kMinJointScale && s <= detail::kMaxJointScale)) return false;
      }
  }
  keys += c.key_count;
  values += n_values;
  return true;
}

// The key interval holding `t`: k with times[k] <= t < times[k + 1], clamped, and the fraction.
void locate(const double* times, uint32_t n, double t, uint32_t& k, double& u, double& dt) {
  u = 0, dt = 0;
  if (n == 1 || t <= times[0]) {
    k = 0;
    return;
  }
  if (t >= times[n - 1]) {
    k = n - 1;
    return;
  }
  uint32_t lo = 0, hi = n - 1;  // times[lo] <= t < times[hi]
  while (hi - lo > 1) {
    const uint32_t mid = lo + (hi - lo) / 2;
    (times[mid] <= t ? lo : hi) = mid;
  }
  k = lo;
  dt = times[lo + 1] - times[lo];
  u = (t - times[lo]) / dt;
}

void sample_channel(const Asset& a, const ChannelRecord& c, double t, JointLocal& out) {
  const double* times = a.key_times + c.key_begin;
  const double* v = a.key_values + c.value_begin;
  const uint32_t m = components(c.path), stride = values_per_key(c);
  uint32_t k;
  double u, dt;
  locate(times, c.key_count, t, k, u, dt);
  double r[4];
  const bool cubic = c.interpolation == uint32_t(format::Interpolation::cubic_spline);
  const double* p0 = v + size_t(k) * stride + (cubic ? m : 0);  // the key's value
  if (u == 0 || c.interpolation == uint32_t(format::Interpolation::step)) {
    for (uint32_t i = 0; i < m; ++i) r[i] = p0[i];
  } else if (cubic) {
    const double* b0 = p0 + m;                      // out-tangent of key k
    const double* a1 = v + size_t(k + 1) * stride;  // in-tangent of key k + 1
    const double* p1 = a1 + m;
    const double u2 = u * u, u3 = u2 * u;
    for (uint32_t i = 0; i < m; ++i)
      r[i] = (2 * u3 - 3 * u2 + 1) * p0[i] + dt * (u3 - 2 * u2 + u) * b0[i] + (-2 * u3 + 3 * u2) * p1[i] +
             dt * (u3 - u2) * a1[i];
  } else {
    const double* p1 = v + size_t(k + 1) * stride;
    if (m == 4) {  // slerp along the shorter arc, keeping p0's sign
      double q0[4], q1[4], d = 0, n0 = 0, n1 = 0;
      for (int i = 0; i < 4; ++i) n0 += p0[i] * p0[i], n1 += p1[i] * p1[i];
      n0 = std::sqrt(n0), n1 = std::sqrt(n1);
      for (int i = 0; i < 4; ++i) q0[i] = p0[i] / n0, q1[i] = p1[i] / n1, d += q0[i] * q1[i];
      if (d < 0)
        for (double& x : q1) x = -x;
      d = std::fabs(d);
      double w0 = 1 - u, w1 = u;
      if (d < 0.9995) {
        const double theta = std::acos(d), s = std::sin(theta);
        w0 = std::sin((1 - u) * theta) / s, w1 = std::sin(u * theta) / s;
      }
      for (int i = 0; i < 4; ++i) r[i] = w0 * q0[i] + w1 * q1[i];
    } else {
      for (uint32_t i = 0; i < m; ++i) r[i] = (1 - u) * p0[i] + u * p1[i];
    }
  }
  if (m == 4) {
    const double n = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    for (int i = 0; i < 4; ++i) out.rotation[i] = float(n > 0 ? r[i] / n : (i == 3 ? 1.0 : 0.0));
  } else {
    float* dst = c.path == uint32_t(format::ChannelPath::translation) ? out.translation : out.scale;
    for (int i = 0; i < 3; ++i) dst[i] = float(r[i]);
  }
}

}  // namespace

Status check_animations(Asset& a, const uint8_t* anim, uint64_t size) {
  if (!anim) return Status::ok;
  if (!a.joint_count || size < sizeof(format::AnimationHeader))
    return Status::bad_skeleton;  // clips animate joints
  const auto& h = *reinterpret_cast<const format::AnimationHeader*>(anim);
  if (h.clip_count == 0 || h.clip_count > kMaxClips || h.channel_count < h.clip_count ||
      h.key_count < h.channel_count)
    return Status::bad_skeleton;
  const uint64_t expect = sizeof h + uint64_t(h.clip_count) * sizeof(ClipRecord) +
                          uint64_t(h.channel_count) * sizeof(ChannelRecord) +
                          8 * (uint64_t(h.key_count) + h.value_count);
  if (size != expect) return Status::bad_skeleton;
  a.animation = &h;
  a.clips = reinterpret_cast<const ClipRecord*>(anim + sizeof h);
  a.channels = reinterpret_cast<const ChannelRecord*>(a.clips + h.clip_count);
  a.key_times = reinterpret_cast<const double*>(a.channels + h.channel_count);
  a.key_values = a.key_times + h.key_count;
  uint64_t channels = 0, keys = 0, values = 0;
  bool ok = true;
  for (uint32_t c = 0; c < h.clip_count && ok; ++c) {
    const ClipRecord& clip = a.clips[c];
    ok = name_ok(clip.name) && clip.channel_begin == channels && clip.channel_count > 0 &&
         channels + clip.channel_count <= h.channel_count && clip.duration >= 0 && clip.duration <= 1e7;
    for (uint32_t k = 0; k < c && ok; ++k) ok = std::strcmp(a.clips[k].name, clip.name) != 0;
    for (uint32_t k = 0; k < clip.channel_count && ok; ++k)
      ok = channel_ok(a, a.channels[clip.channel_begin + k], clip, keys, values);
    channels += clip.channel_count;
  }
  ok = ok && channels == h.channel_count && keys == h.key_count && values == h.value_count;
  if (!ok) {
    a.animation = nullptr, a.clips = nullptr, a.channels = nullptr, a.key_times = nullptr,
    a.key_values = nullptr;
    return Status::bad_skeleton;
  }
  return Status::ok;
}

uint32_t asset_animation_count(const Asset* a) { return a && a->animation ? a->animation->clip_count : 0; }

Status asset_animation_info(const Asset* a, uint32_t clip, AnimationInfo* out) {
  if (!out || clip >= asset_animation_count(a)) return Status::invalid_argument;
  const ClipRecord& r = a->clips[clip];
  out->name = r.name;
  out->duration = float(r.duration);
  out->channel_count = r.channel_count;
  return Status::ok;
}

int32_t find_animation(const Asset* a, const char* name) {
  if (!name) return -1;
  for (uint32_t c = 0; c < asset_animation_count(a); ++c)
    if (std::strcmp(a->clips[c].name, name) == 0) return int32_t(c);
  return -1;
}

Status sample_animation(const Asset* a, uint32_t clip, float time, JointLocal* locals, size_t joint_count) {
  if (!locals || clip >= asset_animation_count(a) || joint_count != a->joint_count)
    return Status::invalid_argument;
  if (!std::isfinite(time)) return Status::bad_transform;
  const ClipRecord& r = a->clips[clip];
  for (uint32_t k = 0; k < r.channel_count; ++k) {
    const ChannelRecord& c = a->channels[r.channel_begin + k];
    sample_channel(*a, c, double(time), locals[c.joint]);
  }
  return Status::ok;
}

}  // namespace lrc
