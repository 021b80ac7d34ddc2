// lrc-demo: bendable characters driven by gameplay handles (Vulkan 1.2).
//
//   lrc-demo [ASSET.lrc] [--scene NAME|ASSET.lrc] [--samples DIR] [--validate] [--linear] [--iterations K]
//            [--clip NAME] [--skinning all|both|lrc|lbs|dqs]
//   lrc-demo --headless --frames N --size WxH --out DIR [--scene NAME|ASSET.lrc] [--dt S] [--validate]
//            [--iterations K] [--clip NAME] [--skinning all|both|lrc|lbs|dqs] [--drag HANDLE --to X,Y [--grab
//            pivot|vertex]]
//
// Every frame: Scene::animate() fills one lrc::HandleTransform per handle, then
// lrc::PoseJob writes positions + normals of every render vertex straight into the
// host-visible vertex buffer of this frame in flight (the GPU may still read the
// other one), then one indexed draw. The "morph" scene instead plays back lrc-morph
// in-betweens (demo/morph_scene.h). See docs/demo.md.
#include "atomic_file.hpp"
#include "camera.h"
#include "drag.h"
#include "png_write.h"
#include "renderer.h"
#include "scenes.h"
#include "swapchain.h"
#include "tool_cli.hpp"
#include "vulkan_context.h"

#include <GLFW/glfw3.h>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#ifndef LRC_SAMPLES_DIR
#define LRC_SAMPLES_DIR "samples"
#endif

namespace {

struct Options {
  bool headless = false;
  bool validate = false;
  bool wireframe = false;
  bool linear = false;
  bool inject_validation_error = false;  // test hook: proves the messenger counts errors
  int frames = 8;
  bool frames_given = false;  // windowed: quit after `frames` frames (smoke tests)
  uint32_t width = 1280, height = 800;
  float dt = 0.25f;
  std::string out = "frames";
  std::string scene = "creature";  // sample name or path to an .lrc
  std::string samples = LRC_SAMPLES_DIR;
  uint32_t iterations = lrc::kRecommendedIterations;  // PoseJob::iterations (0: one-shot)
  std::string drag_handle;                            // headless scripted drag: "roi/handle"
  glm::vec2 drag_to = glm::vec2(0);                   // ... to this pixel
  bool drag_to_given = false;
  bool drag_vertex = false;    // --grab vertex: press on a handle vertex, not the pivot
  SceneOptions scene_options;  // --clip, --skinning (skinned assets)
};

// A press picks the handle nearest to the cursor within this many (framebuffer) pixels.
constexpr float kPickPixels = 40.0f;

// To stdout for --help (exit 0), to stderr after a usage error (exit 2).
void usage(std::FILE* to) {
  std::fprintf(
      to,
      "usage: lrc-demo [ASSET.lrc] [--scene NAME|ASSET.lrc] [--samples DIR] [--validate] [--linear]\n"
      "                [--iterations K] [--clip NAME] [--skinning all|both|lrc|lbs|dqs] [--source CHAR.glb]\n"
      "       lrc-demo --headless --frames N --size WxH --out DIR [--scene NAME|ASSET.lrc] [--dt S]\n"
      "                [--validate] [--wireframe] [--linear] [--iterations K] [--clip NAME]\n"
      "                [--skinning all|both|lrc|lbs|dqs] [--source CHAR.glb] [--drag HANDLE --to X,Y [--grab "
      "pivot|vertex]]\n"
      "       lrc-demo --help | --version\n"
      "scenes: creature, cactus, figure, arm (skinned; baked into %s), morph (lrc-morph in-betweens in\n"
      "        %s/morph), or any ASSET.lrc, e.g. a skinned glTF baked with lrc-bake CHAR.glb --rig skin\n"
      "--iterations K  as-rigid-as-possible refinement iterations per frame (default %u, 0 = one-shot)\n"
      "--clip NAME     skinned asset: play this baked clip (default: its first; looped), through the\n"
      "                runtime's sampler, forward kinematics and handle transforms from joints;\n"
      "                none: bend and twist the joints procedurally (also without clips)\n"
      "--skinning V    skinned asset: both (default: lrc, and linear blend skinning of the same pose\n"
      "                beside it), all (lrc, dual quaternion and linear blend skinning side by side,\n"
      "                each labelled), lrc, lbs or dqs (one of them alone, in the same place; dqs: dual\n"
      "                quaternion skinning, lrc::skin_dual_quaternion)\n"
      "--source F      the glTF the asset was baked from: draw its material's base colour (texture\n"
      "                with the asset's UVs, baseColorFactor), as an engine loads materials itself\n"
      "--drag HANDLE --to X,Y  headless: after frame 0, press on the handle's pivot (--grab vertex:\n"
      "                on its vertex nearest the middle of the handle on screen) and drag it to pixel X,Y\n"
      "                (reached at frame N/2, then held) as a position-only handle\n"
      "keys: left-drag a handle (position only), drag elsewhere/right-drag orbit, wheel zoom,\n"
      "      1-9/N scene, I refinement on/off, B blend, S skinned view (both, all, lrc, dqs, lbs),\n"
      "      W wireframe, Space pause, R release handles, Esc quit\n",
      LRC_SAMPLES_DIR, LRC_SAMPLES_DIR, unsigned(lrc::kRecommendedIterations));
}

bool ends_with(const std::string& s, const char* suffix) {
  size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

// What parse_options() found: options to run with, a usage error, or --help/--version answered.
enum class Parsed { run, usage_error, answered };

// A flag without a value (--headless, --validate, ...): true when `a` is one, set in `o`.
bool parse_flag(const std::string& a, Options& o) {
  if (a == "--headless")
    o.headless = true;
  else if (a == "--validate")
    o.validate = true;
  else if (a == "--wireframe")
    o.wireframe = true;
  else if (a == "--linear")
    o.linear = true;
  else if (a == "--inject-validation-error")
    o.inject_validation_error = true;
  else
    return false;
  return true;
}

// What an option that takes a value needs, for "--x needs ..." (null: not such an option).
const char* value_wanted(const std::string& a) {
  static const char* const kWanted[][2] = {
      {"--frames", "a count"},
      {"--size", "WxH"},
      {"--out", "a folder"},
      {"--scene", "a scene name or .lrc path"},
      {"--samples", "a folder"},
      {"--dt", "seconds"},
      {"--iterations", "a count"},
      {"--clip", "a clip name"},
      {"--source", "the .glb/.gltf the asset was baked from"},
      {"--skinning", "all, both, lrc, lbs or dqs"},
      {"--drag", "a handle name (ROI/HANDLE)"},
      {"--to", "X,Y pixels"},
      {"--grab", "pivot or vertex"},
  };
  for (const auto& w : kWanted)
    if (a == w[0]) return w[1];
  return nullptr;
}

bool parse_size(const char* v, Options& o) {
  unsigned w = 0, h = 0;
  if (std::sscanf(v, "%ux%u", &w, &h) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192) {
    std::fprintf(stderr, "lrc-demo: bad --size %s (want WxH, 16..8192)\n", v);
    return false;
  }
  o.width = w;
  o.height = h;
  return true;
}

bool parse_iterations(const char* v, Options& o) {
  char* end = nullptr;
  const long k = std::strtol(v, &end, 10);
  if (end == v || *end || k < 0 || k > long(lrc::kMaxIterations)) {
    std::fprintf(stderr, "lrc-demo: bad --iterations %s (want 0..%u)\n", v, unsigned(lrc::kMaxIterations));
    return false;
  }
  o.iterations = uint32_t(k);
  return true;
}

// --skinning's words, in the order key S cycles through them.
constexpr struct {
  const char* name;
  SkinView view;
} kSkinViews[] = {{"both", SkinView::both},
                  {"all", SkinView::all},
                  {"lrc", SkinView::lrc},
                  {"dqs", SkinView::dqs},
                  {"lbs", SkinView::lbs}};
constexpr size_t kSkinViewCount = sizeof kSkinViews / sizeof kSkinViews[0];

bool parse_skinning(const char* v, Options& o) {
  for (const auto& k : kSkinViews)
    if (std::strcmp(v, k.name) == 0) {
      o.scene_options.skin_view = k.view;
      return true;
    }
  std::fprintf(stderr, "lrc-demo: bad --skinning %s (want all, both, lrc, lbs or dqs)\n", v);
  return false;
}

bool parse_drag_to(const char* v, Options& o) {
  float x = 0, y = 0;
  char tail = 0;
  if (std::sscanf(v, "%f,%f%c", &x, &y, &tail) != 2 || !std::isfinite(x) || !std::isfinite(y)) {
    std::fprintf(stderr, "lrc-demo: bad --to %s (want X,Y in pixels)\n", v);
    return false;
  }
  o.drag_to = glm::vec2(x, y);
  o.drag_to_given = true;
  return true;
}

bool parse_grab(const char* v, Options& o) {
  if (std::strcmp(v, "pivot") != 0 && std::strcmp(v, "vertex") != 0) {
    std::fprintf(stderr, "lrc-demo: bad --grab %s (want pivot or vertex)\n", v);
    return false;
  }
  o.drag_vertex = std::strcmp(v, "vertex") == 0;
  return true;
}

// Option `a` with its value `v` (value_wanted(a) is not null); false after a usage error.
bool parse_value(const std::string& a, const char* v, Options& o) {
  if (a == "--frames") {
    o.frames = std::atoi(v);
    o.frames_given = true;
    return o.frames >= 1;
  }
  if (a == "--size") return parse_size(v, o);
  if (a == "--iterations") return parse_iterations(v, o);
  if (a == "--skinning") return parse_skinning(v, o);
  if (a == "--to") return parse_drag_to(v, o);
  if (a == "--grab") return parse_grab(v, o);
  if (a == "--dt") o.dt = float(std::atof(v));
  if (a == "--out") o.out = v;
  if (a == "--scene") o.scene = v;
  if (a == "--samples") o.samples = v;
  if (a == "--clip") o.scene_options.clip = v;
  if (a == "--source") o.scene_options.source = v;
  if (a == "--drag") o.drag_handle = v;
  return true;
}

// The checks across options, once all are read.
bool options_agree(const Options& o) {
  if (!o.drag_handle.empty() != o.drag_to_given) {
    std::fprintf(stderr, "lrc-demo: --drag HANDLE and --to X,Y go together\n");
    return false;
  }
  if (!o.drag_handle.empty() && (!o.headless || o.frames < 2)) {
    std::fprintf(stderr,
                 "lrc-demo: --drag is a headless script: it needs --headless and --frames 2 or more\n");
    return false;
  }
  return true;
}

Parsed parse_options(int argc, char** argv, Options& o) {
#ifndef NDEBUG
  o.validate = true;  // validation on in debug builds
#endif
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (parse_flag(a, o)) continue;
    if (const char* wanted = value_wanted(a)) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "lrc-demo: %s needs %s\n", a.c_str(), wanted);
        return Parsed::usage_error;
      }
      if (!parse_value(a, argv[++i], o)) return Parsed::usage_error;
    } else if (a == "-h" || a == "--help") {
      usage(stdout);
      return Parsed::answered;
    } else if (a == "--version") {
      std::fputs(lrc::tools::version_line("lrc-demo").c_str(), stdout);
      return Parsed::answered;
    } else if (!a.empty() && a[0] != '-') {
      o.scene = a;
    } else {
      std::fprintf(stderr, "lrc-demo: unknown option %s\n", a.c_str());
      return Parsed::usage_error;
    }
  }
  return options_agree(o) ? Parsed::run : Parsed::usage_error;
}

struct SceneEntry {
  std::string name, path;
};

SceneEntry resolve_scene(const Options& o, const std::string& scene) {
  if (ends_with(scene, ".lrc")) {
    std::string base =
        scene.substr(scene.find_last_of('/') == std::string::npos ? 0 : scene.find_last_of('/') + 1);
    return {base.substr(0, base.size() - 4), scene};
  }
  if (scene == kMorphScene) return {scene, o.samples + "/morph"};  // a folder of in-between OBJs
  return {scene, o.samples + "/" + scene + ".lrc"};
}

gpu::MeshConstants make_constants(const Scene& scene, const Camera& camera) {
  gpu::MeshConstants c = {};
  c.view_projection = camera_projection(camera) * camera_view(camera);
  c.camera_position = glm::vec4(camera_eye(camera), 1.0f);
  c.base_color = glm::vec4(scene.base_color, 1.0f);
  c.accent_color = glm::vec4(scene.accent_color, 0.0f);
  // Key light from the upper front-right of the camera (follows the orbit), plus ambient.
  glm::vec3 eye_dir = glm::normalize(camera_eye(camera) - camera.target);
  glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), eye_dir));
  glm::vec3 light = glm::normalize(eye_dir * 0.7f + right * 0.5f + glm::vec3(0, 0.9f, 0));
  c.light_direction = glm::vec4(light, 0.6f);
  return c;
}

void set_clear_color(Renderer& renderer) {
  // Neutral grey-blue (linear), about sRGB (119, 122, 130).
  renderer.clear_color[0] = float(LRC_BACKGROUND_R);
  renderer.clear_color[1] = float(LRC_BACKGROUND_G);
  renderer.clear_color[2] = float(LRC_BACKGROUND_B);
  renderer.clear_color[3] = 1.0f;
}

int finish_validation(const VulkanContext& ctx, const ValidationStats& stats) {
  if (!ctx.validation) return 0;
  if (stats.warnings || stats.errors) {
    std::fprintf(stderr, "lrc-demo: validation reported %d warning(s) and %d error(s)\n", stats.warnings,
                 stats.errors);
    return 3;
  }
  std::printf("lrc-demo: validation clean (0 warnings, 0 errors)\n");
  return 0;
}

// Test hook (--inject-validation-error): an invalid call on purpose, so the demo's
// tests prove that the validation messenger counts errors (size 0 is
// VUID-VkBufferCreateInfo-size-00912).
void make_invalid_vulkan_call(const VulkanContext& ctx) {
  VkBufferCreateInfo bad = {VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bad.usage = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
  VkBuffer buffer = VK_NULL_HANDLE;
  if (vkCreateBuffer(ctx.device, &bad, nullptr, &buffer) == VK_SUCCESS && buffer)
    vkDestroyBuffer(ctx.device, buffer, nullptr);
}

// The scripted drag's outcome, for the frame checker (lrc_check_frames --drag):
// the pixels pressed and aimed at, where the position target (pivot + t) and the
// posed handle centroid project, how far t left the drag plane, and how rigidly
// the PoseJob output carried the handle about the target (max over its vertices
// of | |x - (p + t)| - |x_rest - p| |); lengths relative to the framing radius.
bool write_drag_report(const std::string& path, const Scene& scene, const Drag& drag, glm::vec2 press,
                       glm::vec2 target, const glm::mat4& vp, float width, float height, float radius) {
  const HandleState& h = scene.handles[size_t(drag.handle)];
  const glm::vec3 goal = h.pivot + h.drag_translation;
  float rigid = 0.0f;
  glm::vec3 centroid(0);
  for (size_t k = 0; k < h.posed_vertices.size(); ++k) {
    rigid = std::max(rigid, std::fabs(glm::length(h.posed_vertices[k] - goal) -
                                      glm::length(h.rest_vertices[k] - h.pivot)));
    centroid += h.posed_vertices[k] / float(h.posed_vertices.size());
  }
  const glm::vec3 pivot_px = camera_project(vp, goal, width, height);
  const glm::vec3 grabbed = grabbed_point(scene, drag);
  const glm::vec3 grabbed_px = camera_project(vp, grabbed, width, height);
  const glm::vec3 centroid_px = camera_project(vp, centroid, width, height);
  const glm::vec3 rest_px = camera_project(vp, h.rest_centroid, width, height);
  const float depth = glm::dot(grabbed - drag.plane_point, drag.plane_normal);
  lrc::tools::AtomicFile file(path);
  if (FILE* f = file.file()) {
    std::fprintf(f, "handle %s\npress %.2f %.2f\ntarget %.2f %.2f\npivot %.2f %.2f\ndepth %.3g\nrigid %.3g\n",
                 h.name.c_str(), double(press.x), double(press.y), double(target.x), double(target.y),
                 double(pivot_px.x), double(pivot_px.y), double(depth / radius), double(rigid / radius));
    if (drag.vertex >= 0)
      std::fprintf(f, "grab vertex %d\n", drag.vertex);
    else
      std::fprintf(f, "grab pivot\n");
    std::fprintf(f, "grabbed %.2f %.2f\n", double(grabbed_px.x), double(grabbed_px.y));
    std::fprintf(f, "rest_centroid %.2f %.2f\ncentroid %.2f %.2f\n", double(rest_px.x), double(rest_px.y),
                 double(centroid_px.x), double(centroid_px.y));
  }
  const std::string problem = file.file() ? file.commit() : file.error();
  if (!problem.empty()) std::fprintf(stderr, "lrc-demo: %s\n", problem.c_str());
  std::printf(
      "lrc-demo: dragged %s by its %s from (%.1f, %.1f) to (%.1f, %.1f): the %s is at (%.1f, %.1f), the "
      "pivot at "
      "(%.1f, %.1f), the centroid at (%.1f, %.1f)\n",
      h.name.c_str(), drag.vertex >= 0 ? "vertex" : "pivot", double(press.x), double(press.y),
      double(target.x), double(target.y), drag.vertex >= 0 ? "vertex" : "pivot", double(grabbed_px.x),
      double(grabbed_px.y), double(pivot_px.x), double(pivot_px.y), double(centroid_px.x),
      double(centroid_px.y));
  return problem.empty();
}

// ---------------------------------------------------------------------------
// What both loops share: the scene, its GPU buffers, its camera, a frame's pose.
// ---------------------------------------------------------------------------

// One scene on the GPU: its vertex buffers (one per frame in flight), index buffer,
// surface attributes and texture, the ground disc under it, and the camera framing it.
struct Stage {
  std::unique_ptr<Scene> scene;
  MeshBuffers mesh, ground;
  Camera camera;
};

// The scene `entry` with the command line's blend and refinement; null after
// printing why it cannot be loaded.
std::unique_ptr<Scene> load_configured_scene(const Options& o, const SceneEntry& entry,
                                             const SceneOptions& options) {
  std::string error;
  std::unique_ptr<Scene> scene = load_scene(entry.path, entry.name, options, error);
  if (!scene) {
    std::fprintf(stderr, "lrc-demo: %s\n", error.c_str());
    return nullptr;
  }
  if (o.linear) scene->set_blend(lrc::Blend::linear);
  scene->set_iterations(o.iterations);
  return scene;
}

// Uploads the stage's scene (indices, surface attributes, texture, ground) and
// frames it with a fresh camera for a view of this aspect ratio.
void upload_stage(const VulkanContext& ctx, const Renderer& renderer, Stage& stage, float aspect) {
  const Scene& scene = *stage.scene;
  create_mesh_buffers(ctx, stage.mesh, scene.indices(), scene.index_count(), scene.surface.data(),
                      scene.vertex_count());
  if (const BaseColor& m = scene.material; m.width)
    create_texture(ctx, renderer, stage.mesh.texture, m.rgba.data(), m.width, m.height, m.repeat_u,
                   m.repeat_v);
  create_ground(ctx, stage.ground, scene.centre.x, scene.centre.z, scene.radius, scene.floor_y,
                scene.footprint.x, scene.footprint.y);
  stage.camera = Camera{};
  stage.camera.aspect = aspect;
  stage.camera.yaw = scene.camera_yaw;
  stage.camera.pitch = scene.camera_pitch;
  camera_frame(stage.camera, scene.centre, scene.radius, scene.frame_half_height);
}

// Frees the GPU buffers and the scene (the device must be idle).
void destroy_stage(const VulkanContext& ctx, Stage& stage) {
  destroy_mesh_buffers(ctx, stage.mesh);
  destroy_mesh_buffers(ctx, stage.ground);
  stage.scene.reset();
}

// The engine part of a frame: the scene's motion at time t, then its vertices
// (PoseJob, skinning or playback) straight into frame slot `slot`'s host-visible
// vertex buffer. False with `error` naming the problem.
bool pose_frame(Stage& stage, int slot, float t, std::string& error) {
  stage.scene->animate(t);
  return stage.scene->pose(static_cast<gpu::DrawVertex*>(stage.mesh.vertices[slot].data),
                           stage.scene->vertex_count(), error);
}

// Resets `cmd`, begins it and records the stage's mesh pass into `framebuffer`
// (the caller adds what follows the pass and ends the buffer).
void record_stage(VkCommandBuffer cmd, const Renderer& renderer, VkFramebuffer framebuffer, VkExtent2D extent,
                  const Stage& stage, int slot, bool wireframe) {
  const gpu::MeshConstants constants = make_constants(*stage.scene, stage.camera);
  VK_CHECK(vkResetCommandBuffer(cmd, 0));
  VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
  record_mesh_pass(cmd, renderer, framebuffer, extent, stage.mesh, &stage.ground, slot, constants, wireframe);
}

// ---------------------------------------------------------------------------
// Headless: offscreen VkImage render targets, copy to a host buffer, PNG frames.
// ---------------------------------------------------------------------------

// One frame in flight offscreen: colour + depth images, the host buffer its
// colour is copied into, and the frame it holds until written (-1: none).
struct Target {
  Image color, depth;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  Buffer readback;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  int pending_frame = -1;
};

constexpr VkFormat kHeadlessColorFormat = VK_FORMAT_R8G8B8A8_SRGB;  // PNG bytes are sRGB-encoded

void create_target(const VulkanContext& ctx, const Renderer& renderer, VkExtent2D extent, Target& t) {
  create_image(ctx, t.color, extent.width, extent.height, kHeadlessColorFormat,
               VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
               VK_IMAGE_ASPECT_COLOR_BIT);
  create_image(ctx, t.depth, extent.width, extent.height, renderer.depth_format,
               VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
  t.framebuffer = create_framebuffer(ctx, renderer, t.color.view, t.depth.view, extent);
  create_buffer(ctx, t.readback, VkDeviceSize(extent.width) * extent.height * 4,
                VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  VkCommandBufferAllocateInfo alloc = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = ctx.command_pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &t.cmd));
  VkFenceCreateInfo fence_info = {VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VK_CHECK(vkCreateFence(ctx.device, &fence_info, nullptr, &t.fence));
}

void destroy_target(const VulkanContext& ctx, Target& t) {
  vkDestroyFence(ctx.device, t.fence, nullptr);
  vkFreeCommandBuffers(ctx.device, ctx.command_pool, 1, &t.cmd);
  destroy_buffer(ctx, t.readback);
  vkDestroyFramebuffer(ctx.device, t.framebuffer, nullptr);
  destroy_image(ctx, t.depth);
  destroy_image(ctx, t.color);
}

// Records the stage into the target and the copy of its colour into the host
// buffer, and submits it (signalling the target's fence).
void submit_target(const VulkanContext& ctx, const Renderer& renderer, VkExtent2D extent, const Stage& stage,
                   int slot, bool wireframe, Target& t) {
  record_stage(t.cmd, renderer, t.framebuffer, extent, stage, slot, wireframe);
  // The render pass left the image in TRANSFER_SRC_OPTIMAL after a colour->transfer dependency.
  VkBufferImageCopy region = {};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent.width, extent.height, 1};
  vkCmdCopyImageToBuffer(t.cmd, t.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, t.readback.buffer, 1,
                         &region);
  VkBufferMemoryBarrier to_host = {VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
  to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  to_host.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_host.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  to_host.buffer = t.readback.buffer;
  to_host.size = VK_WHOLE_SIZE;
  vkCmdPipelineBarrier(t.cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1,
                       &to_host, 0, nullptr);
  VK_CHECK(vkEndCommandBuffer(t.cmd));
  VkSubmitInfo submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &t.cmd;
  VK_CHECK(vkQueueSubmit(ctx.queue, 1, &submit, t.fence));
}

// Waits for the target's frame and writes it as OUT/frame_NNNN.png; false if the write failed.
bool write_target(const VulkanContext& ctx, const std::string& out, VkExtent2D extent, Target& t) {
  VK_CHECK(vkWaitForFences(ctx.device, 1, &t.fence, VK_TRUE, UINT64_MAX));
  VK_CHECK(vkResetFences(ctx.device, 1, &t.fence));
  char name[64];
  std::snprintf(name, sizeof name, "/frame_%04d.png", t.pending_frame);
  t.pending_frame = -1;
  return write_png_rgb((out + name).c_str(), extent.width, extent.height,
                       static_cast<const uint8_t*>(t.readback.data));
}

// Where each handle (and each of Scene::marks) sits in the rest frame, in pixels
// (OUT/handles.txt, for the frame checker).
void write_handles_file(const std::string& path, const Scene& scene, const glm::mat4& vp, VkExtent2D extent) {
  lrc::tools::AtomicFile handles_file(path);
  if (FILE* f = handles_file.file()) {
    for (const HandleState& h : scene.handles) {
      glm::vec3 p = camera_project(vp, h.rest_centroid, float(extent.width), float(extent.height));
      std::fprintf(f, "%s %.1f %.1f\n", h.name.c_str(), p.x, p.y);
    }
    for (const auto& [name, point] : scene.marks) {
      const glm::vec3 p = camera_project(vp, point, float(extent.width), float(extent.height));
      std::fprintf(f, "%s %.1f %.1f\n", name.c_str(), p.x, p.y);
    }
  }
  const std::string problem = handles_file.file() ? handles_file.commit() : handles_file.error();
  if (!problem.empty()) std::fprintf(stderr, "lrc-demo: %s\n", problem.c_str());
}

// The index of the handle --drag names, or -1 after printing the scene's handles.
int find_drag_handle(const Options& o, const Scene& scene, const std::string& scene_name) {
  std::string names;
  int found = -1;
  for (size_t i = 0; i < scene.handles.size(); ++i) {
    if (scene.handles[i].name == o.drag_handle) found = int(i);
    names += (names.empty() ? "" : ", ") + scene.handles[i].name;
  }
  if (found < 0)
    std::fprintf(stderr, "lrc-demo: --drag %s: scene %s has no such handle (it has: %s)\n",
                 o.drag_handle.c_str(), scene_name.c_str(), names.empty() ? "none" : names.c_str());
  return found;
}

// The headless scripted drag (--drag HANDLE --to X,Y), through the same calls as
// the mouse: pressed after frame 0 on the handle's pivot (or its vertex nearest
// the handle's middle on screen), then the cursor moves straight to --to,
// reached at frame N/2 and held there.
struct ScriptedDrag {
  int handle = -1;  // -1: no drag (none asked for, or the press missed)
  Drag drag;
  glm::vec2 press = glm::vec2(0);
};

// Where the press lands: the handle's pivot, or with --grab vertex its posed vertex
// nearest the middle of its vertices on screen.
glm::vec2 drag_press_pixel(const Options& o, const HandleState& h, const glm::mat4& vp, float w, float hgt) {
  glm::vec3 p = camera_project(vp, handle_pivot(h), w, hgt);
  if (o.drag_vertex && !h.posed_vertices.empty()) {
    glm::vec3 middle(0);
    for (const glm::vec3& x : h.posed_vertices) middle += x / float(h.posed_vertices.size());
    const glm::vec3 m = camera_project(vp, middle, w, hgt);
    float best = 1e30f;
    for (const glm::vec3& x : h.posed_vertices) {
      const glm::vec3 q = camera_project(vp, x, w, hgt);
      const float d = std::hypot(q.x - m.x, q.y - m.y);
      if (d < best) best = d, p = q;
    }
  }
  return glm::vec2(p.x, p.y);
}

// Before posing frame `frame`: the press at frame 1, then the cursor's move.
// False when the press picks another handle (or none): the drag is then dropped.
bool step_scripted_drag(const Options& o, Stage& stage, int frame, ScriptedDrag& s) {
  if (s.handle < 0 || frame < 1) return true;
  Scene& scene = *stage.scene;
  const glm::mat4 vp = camera_projection(stage.camera) * camera_view(stage.camera);
  const float w = float(o.width), h = float(o.height);
  if (frame == 1) {
    scene.read_back_handles();
    s.press = drag_press_pixel(o, scene.handles[size_t(s.handle)], vp, w, h);
    const glm::vec3 view_direction = glm::normalize(stage.camera.target - camera_eye(stage.camera));
    if (!start_drag(scene, s.drag, vp, view_direction, w, h, s.press.x, s.press.y, kPickPixels) ||
        s.drag.handle != s.handle) {
      std::fprintf(stderr, "lrc-demo: --drag %s: a press on its pivot at (%.1f, %.1f) picks %s\n",
                   o.drag_handle.c_str(), double(s.press.x), double(s.press.y),
                   s.drag.handle < 0 ? "no handle" : scene.handles[size_t(s.drag.handle)].name.c_str());
      s.handle = -1;
      end_drag(s.drag);
      return false;
    }
  }
  const int reach = std::max(1, o.frames / 2);
  const glm::vec2 cursor = s.press + (o.drag_to - s.press) * (float(std::min(frame, reach)) / float(reach));
  move_drag(scene, s.drag, vp, w, h, cursor.x, cursor.y);
  return true;
}

// Headless Vulkan (no surface); false after printing why.
bool init_headless_vulkan(const Options& o, VulkanContext& ctx, ValidationStats& stats) {
  char message[512];
  if (!create_instance(ctx, nullptr, 0, o.validate, &stats, message, sizeof message) ||
      !create_device(ctx, VK_NULL_HANDLE, message, sizeof message)) {
    std::fprintf(stderr, "lrc-demo: Vulkan initialisation failed: %s\n", message);
    destroy_context(ctx);
    return false;
  }
  return true;
}

// Renders o.frames frames of the stage offscreen into PNGs; the number of failures.
int render_headless_frames(const Options& o, const VulkanContext& ctx, const Renderer& renderer, Stage& stage,
                           ScriptedDrag& drag) {
  const VkExtent2D extent = {o.width, o.height};
  Target targets[kFramesInFlight];
  for (Target& t : targets) create_target(ctx, renderer, extent, t);
  int failures = 0;
  double solve_total = 0.0;
  std::string error;
  for (int frame = 0; frame < o.frames; ++frame) {
    const int slot = frame % kFramesInFlight;
    Target& t = targets[slot];
    if (t.pending_frame >= 0 && !write_target(ctx, o.out, extent, t)) failures++;  // the GPU is done with it
    if (!step_scripted_drag(o, stage, frame, drag)) failures++;
    if (!pose_frame(stage, slot, frame * o.dt, error)) {
      std::fprintf(stderr, "lrc-demo: frame %d: %s\n", frame, error.c_str());
      failures++;
    }
    solve_total += stage.scene->frame_ms;
    submit_target(ctx, renderer, extent, stage, slot, o.wireframe, t);
    t.pending_frame = frame;
  }
  for (int k = 0; k < kFramesInFlight; ++k) {
    Target& t = targets[(o.frames + k) % kFramesInFlight];
    if (t.pending_frame >= 0 && !write_target(ctx, o.out, extent, t)) failures++;
  }
  const Scene& scene = *stage.scene;
  std::printf(
      "lrc-demo: wrote %d frames to %s (%u render vertices, %u triangles, %u handles, mean solve %.3f ms, "
      "%s)\n",
      o.frames, o.out.c_str(), scene.vertex_count(), scene.index_count() / 3, unsigned(scene.handles.size()),
      solve_total / o.frames, scene.state_label().c_str());
  VK_CHECK(vkDeviceWaitIdle(ctx.device));
  for (Target& t : targets) destroy_target(ctx, t);
  return failures;
}

int run_headless(const Options& o) {
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (!std::filesystem::is_directory(o.out)) {
    std::fprintf(stderr, "lrc-demo: cannot create output folder %s: %s\n", o.out.c_str(),
                 ec.message().c_str());
    return 1;
  }
  const SceneEntry entry = resolve_scene(o, o.scene);
  Stage stage;
  if (!(stage.scene = load_configured_scene(o, entry, o.scene_options))) return 1;
  ScriptedDrag drag;
  if (!o.drag_handle.empty() && (drag.handle = find_drag_handle(o, *stage.scene, entry.name)) < 0) return 1;

  ValidationStats stats;
  VulkanContext ctx;
  Renderer renderer;
  if (!init_headless_vulkan(o, ctx, stats)) return 2;
  std::printf("lrc-demo: headless on %s, scene %s (%s)\n", ctx.properties.deviceName, entry.name.c_str(),
              entry.path.c_str());
  if (o.inject_validation_error) make_invalid_vulkan_call(ctx);
  create_renderer(ctx, renderer, kHeadlessColorFormat, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  set_clear_color(renderer);
  if (o.wireframe && !renderer.wireframe)
    std::fprintf(stderr, "lrc-demo: fillModeNonSolid unsupported, no wireframe\n");
  upload_stage(ctx, renderer, stage, float(o.width) / float(o.height));
  const glm::mat4 vp = camera_projection(stage.camera) * camera_view(stage.camera);
  write_handles_file(o.out + "/handles.txt", *stage.scene, vp, {o.width, o.height});

  int failures = render_headless_frames(o, ctx, renderer, stage, drag);
  if (drag.handle >= 0 &&
      !write_drag_report(o.out + "/drag.txt", *stage.scene, drag.drag, drag.press, o.drag_to, vp,
                         float(o.width), float(o.height), stage.scene->radius))
    failures++;
  VK_CHECK(vkDeviceWaitIdle(ctx.device));
  destroy_stage(ctx, stage);
  destroy_renderer(ctx, renderer);
  const int validation = finish_validation(ctx, stats);
  destroy_context(ctx);
  return failures ? 1 : validation;
}
// ---------------------------------------------------------------------------
// Windowed: GLFW + swapchain, interactive handles.
// ---------------------------------------------------------------------------
struct Input {
  bool resized = false;
  double mouse_x = 0, mouse_y = 0;
  bool orbiting = false;
  Drag drag;           // the handle being dragged (drag.handle = -1: none)
  int key_scene = -1;  // requested scene index
  bool next_scene = false, toggle_wire = false, toggle_pause = false, toggle_blend = false, reset = false;
  bool toggle_refine = false, next_skin_view = false;
  // The smoke test's scripted mouse (FrameHooks): press on handle 0's pivot, move, release.
  bool script_press = false, script_cursor = false;
  double script_x = 0, script_y = 0;
  float scroll = 0.0f;
  bool pressed = false, released = false;
};

void on_framebuffer_size(GLFWwindow* window, int, int) {
  static_cast<Input*>(glfwGetWindowUserPointer(window))->resized = true;
}

void on_key(GLFWwindow* window, int key, int, int action, int) {
  if (action != GLFW_PRESS) return;
  Input* in = static_cast<Input*>(glfwGetWindowUserPointer(window));
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9) in->key_scene = key - GLFW_KEY_1;
  if (key == GLFW_KEY_N) in->next_scene = true;
  if (key == GLFW_KEY_W) in->toggle_wire = true;
  if (key == GLFW_KEY_SPACE) in->toggle_pause = true;
  if (key == GLFW_KEY_B) in->toggle_blend = true;
  if (key == GLFW_KEY_I) in->toggle_refine = true;
  if (key == GLFW_KEY_S) in->next_skin_view = true;
  if (key == GLFW_KEY_R) in->reset = true;
  if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window, GLFW_TRUE);
}

void on_mouse_button(GLFWwindow* window, int button, int action, int) {
  Input* in = static_cast<Input*>(glfwGetWindowUserPointer(window));
  if (button == GLFW_MOUSE_BUTTON_LEFT || button == GLFW_MOUSE_BUTTON_RIGHT) {
    if (action == GLFW_PRESS) {
      in->pressed = button == GLFW_MOUSE_BUTTON_LEFT;
      in->orbiting = button == GLFW_MOUSE_BUTTON_RIGHT;
    } else {
      in->released = true;
    }
  }
}

void on_scroll(GLFWwindow* window, double, double dy) {
  static_cast<Input*>(glfwGetWindowUserPointer(window))->scroll += float(dy);
}

// What the windowed loop calls back; empty for an interactive run.
struct FrameHooks {
  std::function<void(uint64_t frames_done)> after_frame;
  std::function<void(VkExtent2D extent)> swapchain_recreated;
};

// The windowed smoke test (--frames N, tests/demo/demo_tests.cmake): toggle
// refinement at N/6 (and back at N/2), press the (scripted) mouse on handle 0's
// pivot at N/4, move it 3 window pixels right per frame for 10 frames and release
// it (the loop reports where the pivot landed), resize the window once at N/3,
// press S (the next skinned view, the scene reloaded) at 7N/12, switch to the next
// scene at 2N/3, quit after N frames, and say when the swapchain was recreated.
FrameHooks smoke_test_hooks(const Options& o, GLFWwindow* window, Input& input) {
  FrameHooks hooks;
  const uint64_t frames = uint64_t(o.frames);
  hooks.after_frame = [=, &input](uint64_t done) {
    if (done == frames / 6 || done == frames / 2) input.toggle_refine = true;
    if (done == frames / 4) input.script_press = true;
    if (input.script_cursor && done > frames / 4 && done <= frames / 4 + 10) input.script_x += 3.0;
    if (input.script_cursor && done == frames / 4 + 12) input.released = true;
    if (done == frames / 3) glfwSetWindowSize(window, int(o.width) * 3 / 4, int(o.height) * 2 / 3);
    if (done == frames * 2 / 3) input.next_scene = true;
    if (done == frames * 7 / 12) input.next_skin_view = true;
    if (done >= frames) glfwSetWindowShouldClose(window, GLFW_TRUE);
  };
  hooks.swapchain_recreated = [](VkExtent2D extent) {
    std::printf("lrc-demo: swapchain recreated at %ux%u\n", extent.width, extent.height);
  };
  return hooks;
}

// The windowed demo: the window and its input, Vulkan with a surface, the
// swapchain and per-frame sync, the scene list (keys 1-9, N) and the stage shown.
struct Windowed {
  GLFWwindow* window = nullptr;
  Input input;
  ValidationStats stats;
  VulkanContext ctx;
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VkSurfaceFormatKHR surface_format = {};
  Renderer renderer;
  Swapchain swapchain;
  VkCommandBuffer cmds[kFramesInFlight] = {};
  VkFence fences[kFramesInFlight] = {};
  VkSemaphore acquired[kFramesInFlight] = {};
  std::vector<SceneEntry> entries;
  int current = 0;
  Stage stage;
  SkinView skin_view = SkinView::both;  // what a skinned scene shows (S cycles it)
  bool wireframe = false, paused = false;
  double title_time = 0.0, solve_accum = 0.0;
  int solve_frames = 0;
  uint64_t frame_index = 0;
};

// The scenes keys 1-9 and N switch between: the asset asked for, the samples
// present, the morph scene when lrc-morph made its in-betweens.
bool list_scenes(const Options& o, Windowed& w) {
  int current = -1;
  if (ends_with(o.scene, ".lrc")) w.entries.push_back(resolve_scene(o, o.scene));
  for (const char* name : kSampleScenes) {
    SceneEntry e = resolve_scene(o, name);
    struct stat st;
    if (stat(e.path.c_str(), &st) == 0) w.entries.push_back(e);
    if (!ends_with(o.scene, ".lrc") && o.scene == name) current = int(w.entries.size()) - 1;
  }
  {
    SceneEntry e = resolve_scene(o, kMorphScene);
    struct stat st;
    if (stat((e.path + "/rotation_000.obj").c_str(), &st) == 0) w.entries.push_back(e);
    if (o.scene == kMorphScene) current = int(w.entries.size()) - 1;
  }
  if (w.entries.empty()) {
    std::fprintf(stderr, "lrc-demo: no scenes: pass an ASSET.lrc or build the samples into %s\n",
                 o.samples.c_str());
    return false;
  }
  w.current = current < 0 ? 0 : current;
  return true;
}

bool open_window(const Options& o, Windowed& w) {
  if (!glfwInit()) {
    std::fprintf(stderr,
                 "lrc-demo: Vulkan initialisation failed: glfwInit failed (no display? try --headless)\n");
    return false;
  }
  if (!glfwVulkanSupported()) {
    std::fprintf(stderr, "lrc-demo: Vulkan initialisation failed: GLFW found no Vulkan loader/ICD\n");
    glfwTerminate();
    return false;
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  w.window = glfwCreateWindow(int(o.width), int(o.height), "lrc-demo", nullptr, nullptr);
  if (!w.window) {
    std::fprintf(stderr, "lrc-demo: Vulkan initialisation failed: cannot create a window\n");
    glfwTerminate();
    return false;
  }
  glfwSetWindowUserPointer(w.window, &w.input);
  glfwSetFramebufferSizeCallback(w.window, on_framebuffer_size);
  glfwSetKeyCallback(w.window, on_key);
  glfwSetMouseButtonCallback(w.window, on_mouse_button);
  glfwSetScrollCallback(w.window, on_scroll);
  return true;
}

// Instance, window surface and device; false after printing why (and closing the window).
bool init_windowed_vulkan(const Options& o, Windowed& w) {
  char message[512];
  uint32_t ext_count = 0;
  const char** exts = glfwGetRequiredInstanceExtensions(&ext_count);
  bool ok = create_instance(w.ctx, exts, ext_count, o.validate, &w.stats, message, sizeof message);
  if (ok) {
    VkResult r = glfwCreateWindowSurface(w.ctx.instance, w.window, nullptr, &w.surface);
    if (r != VK_SUCCESS) {
      std::snprintf(message, sizeof message, "glfwCreateWindowSurface failed: %s", vk_result_string(r));
      ok = false;
    }
  }
  if (ok) ok = create_device(w.ctx, w.surface, message, sizeof message);
  if (ok) return true;
  std::fprintf(stderr, "lrc-demo: Vulkan initialisation failed: %s\n", message);
  if (w.surface) vkDestroySurfaceKHR(w.ctx.instance, w.surface, nullptr);
  destroy_context(w.ctx);
  glfwDestroyWindow(w.window);
  glfwTerminate();
  return false;
}

// The renderer for the surface's format, the swapchain and each frame in flight's
// command buffer, fence and image-acquired semaphore.
void create_presentation(Windowed& w) {
  w.surface_format = pick_surface_format(w.ctx, w.surface);
  create_renderer(w.ctx, w.renderer, w.surface_format.format, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
  set_clear_color(w.renderer);
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(w.window, &fb_w, &fb_h);
  create_swapchain(w.ctx, w.renderer, w.surface, w.surface_format, uint32_t(fb_w), uint32_t(fb_h),
                   w.swapchain);
  VkCommandBufferAllocateInfo alloc = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = w.ctx.command_pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = kFramesInFlight;
  VK_CHECK(vkAllocateCommandBuffers(w.ctx.device, &alloc, w.cmds));
  for (int i = 0; i < kFramesInFlight; ++i) {
    VkFenceCreateInfo fence_info = {VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fence_info.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    VK_CHECK(vkCreateFence(w.ctx.device, &fence_info, nullptr, &w.fences[i]));
    VkSemaphoreCreateInfo sem_info = {VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VK_CHECK(vkCreateSemaphore(w.ctx.device, &sem_info, nullptr, &w.acquired[i]));
  }
}

// Everything after the window and device, in reverse order; the run's validation verdict.
int destroy_windowed(Windowed& w) {
  VK_CHECK(vkDeviceWaitIdle(w.ctx.device));
  destroy_stage(w.ctx, w.stage);
  for (int i = 0; i < kFramesInFlight; ++i) {
    vkDestroyFence(w.ctx.device, w.fences[i], nullptr);
    vkDestroySemaphore(w.ctx.device, w.acquired[i], nullptr);
  }
  vkFreeCommandBuffers(w.ctx.device, w.ctx.command_pool, kFramesInFlight, w.cmds);
  destroy_swapchain(w.ctx, w.swapchain);
  destroy_renderer(w.ctx, w.renderer);
  vkDestroySurfaceKHR(w.ctx.instance, w.surface, nullptr);
  const int validation = finish_validation(w.ctx, w.stats);
  destroy_context(w.ctx);
  glfwDestroyWindow(w.window);
  glfwTerminate();
  return validation;
}

// Switches the stage to scene `index` of the list; false after printing why it failed.
bool load_windowed_scene(const Options& o, Windowed& w, int index) {
  VK_CHECK(vkDeviceWaitIdle(w.ctx.device));
  destroy_stage(w.ctx, w.stage);
  // --clip and --source belong to the scene asked for; the other scenes play their defaults.
  SceneOptions options = o.scene_options;
  options.skin_view = w.skin_view;
  if (w.entries[size_t(index)].path != resolve_scene(o, o.scene).path)
    options.clip.clear(), options.source.clear();
  if (!(w.stage.scene = load_configured_scene(o, w.entries[size_t(index)], options))) return false;
  end_drag(w.input.drag);
  const VkExtent2D extent = w.swapchain.extent;
  upload_stage(w.ctx, w.renderer, w.stage, float(extent.width) / float(std::max(1u, extent.height)));
  w.current = index;
  return true;
}

// Key S: the view after `v` in kSkinViews, cyclically.
size_t next_skin_view(SkinView v) {
  for (size_t k = 0; k < kSkinViewCount; ++k)
    if (kSkinViews[k].view == v) return (k + 1) % kSkinViewCount;
  return 0;
}

// The keys since the last frame: scene switches (restarting the motion), toggles,
// R (release the handles, reframe), the wheel. False when a scene fails to load.
bool apply_keys(const Options& o, Windowed& w, double& anim_time) {
  Input& input = w.input;
  int next = -1;
  if (input.key_scene >= 0 && input.key_scene < int(w.entries.size())) next = input.key_scene;
  if (next >= 0 && !load_windowed_scene(o, w, next)) return false;
  if (next >= 0) anim_time = 0.0;
  if (input.next_scene && !load_windowed_scene(o, w, (w.current + 1) % int(w.entries.size()))) return false;
  if (input.next_scene) anim_time = 0.0;
  if (input.next_skin_view) {  // the scene reloaded with the next view
    const size_t view = next_skin_view(w.skin_view);
    w.skin_view = kSkinViews[view].view;
    std::printf("lrc-demo: skinned view %s\n", kSkinViews[view].name);
    if (!load_windowed_scene(o, w, w.current)) return false;
  }
  input.key_scene = -1;
  input.next_scene = input.next_skin_view = false;
  Scene& scene = *w.stage.scene;
  if (input.toggle_wire) w.wireframe = !w.wireframe && w.renderer.wireframe;
  if (input.toggle_pause) w.paused = !w.paused;
  if (input.toggle_blend) scene.toggle_blend();
  if (input.toggle_refine) scene.toggle_refinement();
  if (input.reset) {
    for (HandleState& h : scene.handles) h.dragged = false;
    end_drag(input.drag);
    camera_frame(w.stage.camera, scene.centre, scene.radius, scene.frame_half_height);
  }
  input.toggle_wire = input.toggle_pause = input.toggle_blend = input.reset = input.toggle_refine = false;
  if (input.scroll != 0.0f) camera_zoom(w.stage.camera, input.scroll);
  input.scroll = 0.0f;
  return true;
}

// The smoke test's scripted press on handle 0's pivot (sx, sy: window -> framebuffer pixels).
void script_press(Windowed& w, const glm::mat4& vp, float sx, float sy) {
  Input& input = w.input;
  const Scene& scene = *w.stage.scene;
  if (input.script_press && !scene.handles.empty()) {
    const glm::vec3 p = camera_project(vp, handle_pivot(scene.handles[0]), float(w.swapchain.extent.width),
                                       float(w.swapchain.extent.height));
    input.script_x = double(p.x / sx);
    input.script_y = double(p.y / sy);
    input.script_cursor = input.pressed = true;
  }
  input.script_press = false;
}

// At the smoke test's scripted release: where the dragged pivot landed against the
// cursor (px, py), in framebuffer pixels.
void report_scripted_release(const Windowed& w, const glm::mat4& vp, float px, float py) {
  const Input& input = w.input;
  if (!input.script_cursor || input.drag.handle < 0) return;
  const HandleState& h = w.stage.scene->handles[size_t(input.drag.handle)];
  const glm::vec3 p =
      camera_project(vp, handle_pivot(h), float(w.swapchain.extent.width), float(w.swapchain.extent.height));
  const bool landed = std::hypot(p.x - px, p.y - py) <= 1.0f;
  std::printf("lrc-demo: windowed drag of %s %s: its pivot at (%.1f, %.1f), the cursor at (%.1f, %.1f)\n",
              h.name.c_str(), landed ? "landed" : "failed", double(p.x), double(p.y), double(px), double(py));
}

// The mouse (or the smoke test's scripted cursor): a press picks a handle or
// starts an orbit, a move drags or orbits, a release ends either.
void apply_pointer(Windowed& w) {
  Input& input = w.input;
  Scene& scene = *w.stage.scene;
  Camera& camera = w.stage.camera;
  double mx, my;
  glfwGetCursorPos(w.window, &mx, &my);
  int win_w, win_h;
  glfwGetWindowSize(w.window, &win_w, &win_h);
  const float sx = win_w ? float(w.swapchain.extent.width) / float(win_w) : 1.0f;  // window -> framebuffer
  const float sy = win_h ? float(w.swapchain.extent.height) / float(win_h) : 1.0f;
  const glm::mat4 vp = camera_projection(camera) * camera_view(camera);
  const float fw = float(w.swapchain.extent.width), fh = float(w.swapchain.extent.height);
  script_press(w, vp, sx, sy);
  if (input.script_cursor) mx = input.script_x, my = input.script_y;
  const float px = float(mx) * sx, py = float(my) * sy;
  if (input.pressed) {
    const glm::vec3 view_direction = glm::normalize(camera.target - camera_eye(camera));
    if (!start_drag(scene, input.drag, vp, view_direction, fw, fh, px, py, kPickPixels * sx))
      input.orbiting = true;  // left drag on empty space orbits too
    input.pressed = false;
  }
  if (input.released) {
    report_scripted_release(w, vp, px, py);
    input.script_cursor = false;
    end_drag(input.drag);  // the handle stays where it was left
    input.orbiting = false;
    input.released = false;
  }
  if (input.drag.handle >= 0)
    move_drag(scene, input.drag, vp, fw, fh, px, py);
  else if (input.orbiting)
    camera_orbit(camera, float(mx - input.mouse_x), float(my - input.mouse_y));
  input.mouse_x = mx;
  input.mouse_y = my;
}

// After a resize (or an out-of-date swapchain): waits while minimised, then
// rebuilds the swapchain at the framebuffer's size.
void recreate_swapchain_if_resized(Windowed& w, const FrameHooks& hooks) {
  if (!w.input.resized) return;
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(w.window, &fb_w, &fb_h);
  while ((fb_w == 0 || fb_h == 0) && !glfwWindowShouldClose(w.window)) {
    glfwWaitEvents();
    glfwGetFramebufferSize(w.window, &fb_w, &fb_h);
  }
  VK_CHECK(vkDeviceWaitIdle(w.ctx.device));
  create_swapchain(w.ctx, w.renderer, w.surface, w.surface_format, uint32_t(fb_w), uint32_t(fb_h),
                   w.swapchain);
  w.stage.camera.aspect = float(w.swapchain.extent.width) / float(std::max(1u, w.swapchain.extent.height));
  w.input.resized = false;
  if (hooks.swapchain_recreated) hooks.swapchain_recreated(w.swapchain.extent);
}

// One frame: acquire a swapchain image, pose the scene at anim_time into this
// slot's vertex buffer, record, submit and present. False when the swapchain is
// out of date (input.resized is then set and nothing was drawn).
bool draw_frame(Windowed& w, double anim_time) {
  const int slot = int(w.frame_index % kFramesInFlight);
  VK_CHECK(vkWaitForFences(w.ctx.device, 1, &w.fences[slot], VK_TRUE, UINT64_MAX));
  uint32_t image_index = 0;
  VkResult acquire = vkAcquireNextImageKHR(w.ctx.device, w.swapchain.swapchain, UINT64_MAX, w.acquired[slot],
                                           VK_NULL_HANDLE, &image_index);
  if (acquire == VK_ERROR_OUT_OF_DATE_KHR) {
    w.input.resized = true;
    return false;
  }
  if (acquire != VK_SUCCESS && acquire != VK_SUBOPTIMAL_KHR) VK_CHECK(acquire);
  VK_CHECK(vkResetFences(w.ctx.device, 1, &w.fences[slot]));

  std::string pose_error;
  if (!pose_frame(w.stage, slot, float(anim_time), pose_error))
    std::fprintf(stderr, "lrc-demo: %s\n", pose_error.c_str());
  w.solve_accum += w.stage.scene->frame_ms;
  w.solve_frames++;

  VkCommandBuffer cmd = w.cmds[slot];
  record_stage(cmd, w.renderer, w.swapchain.framebuffers[image_index], w.swapchain.extent, w.stage, slot,
               w.wireframe);
  VK_CHECK(vkEndCommandBuffer(cmd));
  VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubmitInfo submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &w.acquired[slot];
  submit.pWaitDstStageMask = &wait_stage;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &w.swapchain.render_done[image_index];
  VK_CHECK(vkQueueSubmit(w.ctx.queue, 1, &submit, w.fences[slot]));
  VkPresentInfoKHR present = {VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &w.swapchain.render_done[image_index];
  present.swapchainCount = 1;
  present.pSwapchains = &w.swapchain.swapchain;
  present.pImageIndices = &image_index;
  VkResult presented = vkQueuePresentKHR(w.ctx.queue, &present);
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR)
    w.input.resized = true;
  else if (presented != VK_SUCCESS)
    VK_CHECK(presented);
  w.frame_index++;
  return true;
}

// The title bar, every quarter second: the scene, its counts, the mean time per
// frame since the last update and what is shown.
void update_title(Windowed& w, double now) {
  if (now - w.title_time <= 0.25) return;
  const Scene& scene = *w.stage.scene;
  char title[320];
  std::snprintf(title, sizeof title,
                "lrc-demo | %s [%d/%zu] | %u verts, %u tris, %u handles | %s %.3f ms | %s%s%s | "
                "1-5/N scenes, drag handles, I refine, W wire, B blend, S skinning, Space pause, R release",
                scene.name.c_str(), w.current + 1, w.entries.size(), scene.vertex_count(),
                scene.index_count() / 3, unsigned(scene.handles.size()), scene.timing_label(),
                w.solve_frames ? w.solve_accum / w.solve_frames : 0.0, scene.state_label().c_str(),
                w.wireframe ? " | wire" : "", w.paused ? " | paused" : "");
  glfwSetWindowTitle(w.window, title);
  w.title_time = now;
  w.solve_accum = 0.0;
  w.solve_frames = 0;
}

int run_windowed(const Options& o) {
  Windowed w;
  w.skin_view = o.scene_options.skin_view;
  if (!list_scenes(o, w)) return 1;
  if (!open_window(o, w)) return 2;
  if (!init_windowed_vulkan(o, w)) return 2;
  create_presentation(w);
  int exit_code = load_windowed_scene(o, w, w.current) ? 0 : 1;
  const FrameHooks hooks = o.frames_given ? smoke_test_hooks(o, w.window, w.input) : FrameHooks{};
  w.wireframe = o.wireframe;
  double anim_time = 0.0, last = glfwGetTime();
  while (exit_code == 0 && !glfwWindowShouldClose(w.window)) {
    glfwPollEvents();
    const double now = glfwGetTime();
    if (!w.paused) anim_time += now - last;
    last = now;
    if (!apply_keys(o, w, anim_time)) {
      exit_code = 1;
      break;
    }
    apply_pointer(w);
    recreate_swapchain_if_resized(w, hooks);
    if (!draw_frame(w, anim_time)) continue;
    if (hooks.after_frame) hooks.after_frame(w.frame_index);
    update_title(w, now);
  }
  const int validation = destroy_windowed(w);
  return exit_code ? exit_code : validation;
}

// Where the samples are unless --samples says: beside an installed lrc-demo
// (PREFIX/bin/lrc-demo: PREFIX/share/lrc/samples, as `cmake --install` lays them out),
// else the build's samples/ folder (LRC_SAMPLES_DIR).
std::string default_samples_dir() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "lrc" / "samples";
    if (std::filesystem::is_directory(installed, error)) return installed.string();
  }
  return LRC_SAMPLES_DIR;
}

}  // namespace

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  Options options;
  options.samples = default_samples_dir();
  const Parsed parsed = parse_options(argc, argv, options);
  if (parsed == Parsed::answered) return 0;
  if (parsed == Parsed::usage_error) {
    usage(stderr);
    return 2;
  }
  return options.headless ? run_headless(options) : run_windowed(options);
}
