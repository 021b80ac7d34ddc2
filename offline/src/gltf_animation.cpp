#include "gltf_animation.hpp"

#include <algorithm>

namespace lrc::offline::detail {
namespace {

// What a channel animates, and its values' accessor type and width.
struct ChannelTarget {
  ChannelPath path;
  int type;
  size_t width;
};

ChannelTarget channel_target(const std::string& path, const GltfReader& reader, const std::string& what) {
  if (path == "translation") return {ChannelPath::translation, TINYGLTF_TYPE_VEC3, 3};
  if (path == "scale") return {ChannelPath::scale, TINYGLTF_TYPE_VEC3, 3};
  if (path == "rotation") return {ChannelPath::rotation, TINYGLTF_TYPE_VEC4, 4};
  reader.fail(what + ": unknown target path \"" + path + "\"");
}

Interpolation sampler_interpolation(const tinygltf::AnimationSampler& sampler, const GltfReader& reader,
                                    const std::string& what) {
  if (sampler.interpolation.empty() || sampler.interpolation == "LINEAR") return Interpolation::linear;
  if (sampler.interpolation == "STEP") return Interpolation::step;
  if (sampler.interpolation == "CUBICSPLINE") return Interpolation::cubic_spline;
  reader.fail(what + ": unknown interpolation \"" + sampler.interpolation + "\"");
}

// Channel `gc` of animation `ga` on skeleton joint `joint`: its keys' times (at
// least one, not decreasing) and values (three per key for cubic splines).
AnimationChannel read_channel(const tinygltf::Animation& ga, const tinygltf::AnimationChannel& gc,
                              uint32_t joint, const GltfReader& reader, const std::string& what) {
  AnimationChannel channel;
  channel.joint = joint;
  const ChannelTarget target = channel_target(gc.target_path, reader, what);
  channel.path = target.path;
  const size_t width = target.width;
  if (gc.sampler < 0 || size_t(gc.sampler) >= ga.samplers.size())
    reader.fail(what + ": sampler " + std::to_string(gc.sampler) + " does not exist");
  const tinygltf::AnimationSampler& sampler = ga.samplers[size_t(gc.sampler)];
  channel.interpolation = sampler_interpolation(sampler, reader, what);
  channel.times = read_values(reader, sampler.input, TINYGLTF_TYPE_SCALAR, 1, false, what + " input");
  if (channel.times.empty()) reader.fail(what + ": no keys");
  for (size_t k = 1; k < channel.times.size(); ++k)
    if (channel.times[k] < channel.times[k - 1])
      reader.fail(what + ": key " + std::to_string(k) + " time " + std::to_string(channel.times[k]) +
                  " is before key " + std::to_string(k - 1) + "'s " + std::to_string(channel.times[k - 1]) +
                  " (times must increase)");
  channel.values = read_values(reader, sampler.output, target.type, width,
                               channel.path == ChannelPath::rotation, what + " output");
  const size_t per_key = (channel.interpolation == Interpolation::cubic_spline ? 3 : 1) * width;
  if (channel.values.size() != channel.times.size() * per_key)
    reader.fail(what + ": " + std::to_string(channel.values.size() / width) + " output values for " +
                std::to_string(channel.times.size()) + " keys (" + sampler.interpolation + ")");
  return channel;
}

// Animation `a`'s channels on the skeleton, with warnings for the ones skipped.
Animation read_animation(const tinygltf::Model& model, size_t a, const GltfReader& reader,
                         const std::vector<int>& node_to_joint, const std::string& name,
                         std::vector<std::string>& warnings) {
  const tinygltf::Animation& ga = model.animations[a];
  Animation animation;
  animation.name = ga.name.empty() ? "animation" + std::to_string(a) : ga.name;
  size_t off_skeleton = 0, morph = 0;
  for (size_t c = 0; c < ga.channels.size(); ++c) {
    const tinygltf::AnimationChannel& gc = ga.channels[c];
    if (gc.target_path == "weights") {
      ++morph;
      continue;
    }
    if (gc.target_node < 0 || size_t(gc.target_node) >= node_to_joint.size() ||
        node_to_joint[size_t(gc.target_node)] < 0) {
      ++off_skeleton;
      continue;
    }
    const std::string what = "animation " + std::to_string(a) + " channel " + std::to_string(c);
    AnimationChannel channel =
        read_channel(ga, gc, uint32_t(node_to_joint[size_t(gc.target_node)]), reader, what);
    animation.duration = std::max(animation.duration, channel.times.back());
    animation.channels.push_back(std::move(channel));
  }
  if (off_skeleton)
    warnings.push_back(name + ": animation \"" + animation.name + "\": " + std::to_string(off_skeleton) +
                       " channel(s) on nodes outside the skin's skeleton skipped");
  if (morph)
    warnings.push_back(name + ": animation \"" + animation.name + "\": " + std::to_string(morph) +
                       " morph-weight channel(s) skipped");
  return animation;
}

}  // namespace

std::vector<Animation> read_animations(const tinygltf::Model& model, const GltfReader& reader,
                                       const std::vector<int>& node_to_joint, const std::string& name,
                                       std::vector<std::string>& warnings) {
  std::vector<Animation> out;
  for (size_t a = 0; a < model.animations.size(); ++a) {
    Animation animation = read_animation(model, a, reader, node_to_joint, name, warnings);
    if (!animation.channels.empty()) out.push_back(std::move(animation));
  }
  return out;
}

}  // namespace lrc::offline::detail
