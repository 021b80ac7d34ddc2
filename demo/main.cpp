// lrc-demo: bendable characters driven by gameplay handles (Vulkan 1.2).
//
//   lrc-demo [ASSET.lrc] [--scene NAME|ASSET.lrc] [--samples DIR] [--validate] [--linear] [--iterations K]
//            [--clip NAME] [--skinning both|lrc|lbs|dqs]
//   lrc-demo --headless --frames N --size WxH --out DIR [--scene NAME|ASSET.lrc] [--dt S] [--validate]
//            [--iterations K] [--clip NAME] [--skinning both|lrc|lbs|dqs] [--drag HANDLE --to X,Y [--grab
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
      "                [--iterations K] [--clip NAME] [--skinning both|lrc|lbs|dqs] [--source CHAR.glb]\n"
      "       lrc-demo --headless --frames N --size WxH --out DIR [--scene NAME|ASSET.lrc] [--dt S]\n"
      "                [--validate] [--wireframe] [--linear] [--iterations K] [--clip NAME]\n"
      "                [--skinning both|lrc|lbs|dqs] [--source CHAR.glb] [--drag HANDLE --to X,Y [--grab "
      "pivot|vertex]]\n"
      "       lrc-demo --help | --version\n"
      "scenes: creature, cactus, figure, arm (skinned; baked into %s), morph (lrc-morph in-betweens in\n"
      "        %s/morph), or any ASSET.lrc, e.g. a skinned glTF baked with lrc-bake CHAR.glb --rig skin\n"
      "--iterations K  as-rigid-as-possible refinement iterations per frame (default %u, 0 = one-shot)\n"
      "--clip NAME     skinned asset: play this baked clip (default: its first; looped), through the\n"
      "                runtime's sampler, forward kinematics and handle transforms from joints;\n"
      "                none: bend and twist the joints procedurally (also without clips)\n"
      "--skinning V    skinned asset: both (default: lrc, and linear blend skinning of the same pose\n"
      "                beside it), lrc, lbs or dqs (one of them alone, in the same place; dqs: dual\n"
      "                quaternion skinning, lrc::skin_dual_quaternion)\n"
      "--source F      the glTF the asset was baked from: draw its material's base colour (texture\n"
      "                with the asset's UVs, baseColorFactor), as an engine loads materials itself\n"
      "--drag HANDLE --to X,Y  headless: after frame 0, press on the handle's pivot (--grab vertex:\n"
      "                on its vertex nearest the middle of the handle on screen) and drag it to pixel X,Y\n"
      "                (reached at frame N/2, then held) as a position-only handle\n"
      "keys: left-drag a handle (position only), drag elsewhere/right-drag orbit, wheel zoom,\n"
      "      1-9/N scene, I refinement on/off, B blend, W wireframe, Space pause, R release handles, Esc "
      "quit\n",
      LRC_SAMPLES_DIR, LRC_SAMPLES_DIR, unsigned(lrc::kRecommendedIterations));
}

bool ends_with(const std::string& s, const char* suffix) {
  size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

// What parse_options() found: options to run with, a usage error, or --help/--version answered.
enum class Parsed { run, usage_error, answered };

Parsed parse_options(int argc, char** argv, Options& o) {
#ifndef NDEBUG
  o.validate = true;  // validation on in debug builds
#endif
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&](const char* what) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "lrc-demo: %s needs %s\n", a.c_str(), what);
        return nullptr;
      }
      return argv[++i];
    };
    const char* v = nullptr;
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
    else if (a == "--frames") {
      if (!(v = next("a count"))) return Parsed::usage_error;
      o.frames = std::atoi(v);
      o.frames_given = true;
      if (o.frames < 1) return Parsed::usage_error;
    } else if (a == "--size") {
      if (!(v = next("WxH"))) return Parsed::usage_error;
      unsigned w = 0, h = 0;
      if (std::sscanf(v, "%ux%u", &w, &h) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192) {
        std::fprintf(stderr, "lrc-demo: bad --size %s (want WxH, 16..8192)\n", v);
        return Parsed::usage_error;
      }
      o.width = w;
      o.height = h;
    } else if (a == "--out") {
      if (!(v = next("a folder"))) return Parsed::usage_error;
      o.out = v;
    } else if (a == "--scene") {
      if (!(v = next("a scene name or .lrc path"))) return Parsed::usage_error;
      o.scene = v;
    } else if (a == "--samples") {
      if (!(v = next("a folder"))) return Parsed::usage_error;
      o.samples = v;
    } else if (a == "--dt") {
      if (!(v = next("seconds"))) return Parsed::usage_error;
      o.dt = float(std::atof(v));
    } else if (a == "--iterations") {
      if (!(v = next("a count"))) return Parsed::usage_error;
      char* end = nullptr;
      const long k = std::strtol(v, &end, 10);
      if (end == v || *end || k < 0 || k > long(lrc::kMaxIterations)) {
        std::fprintf(stderr, "lrc-demo: bad --iterations %s (want 0..%u)\n", v,
                     unsigned(lrc::kMaxIterations));
        return Parsed::usage_error;
      }
      o.iterations = uint32_t(k);
    } else if (a == "--clip") {
      if (!(v = next("a clip name"))) return Parsed::usage_error;
      o.scene_options.clip = v;
    } else if (a == "--source") {
      if (!(v = next("the .glb/.gltf the asset was baked from"))) return Parsed::usage_error;
      o.scene_options.source = v;
    } else if (a == "--skinning") {
      if (!(v = next("both, lrc, lbs or dqs"))) return Parsed::usage_error;
      const std::string view = v;
      if (view == "both")
        o.scene_options.skin_view = SkinView::both;
      else if (view == "lrc")
        o.scene_options.skin_view = SkinView::lrc;
      else if (view == "lbs")
        o.scene_options.skin_view = SkinView::lbs;
      else if (view == "dqs")
        o.scene_options.skin_view = SkinView::dqs;
      else {
        std::fprintf(stderr, "lrc-demo: bad --skinning %s (want both, lrc, lbs or dqs)\n", v);
        return Parsed::usage_error;
      }
    } else if (a == "--drag") {
      if (!(v = next("a handle name (ROI/HANDLE)"))) return Parsed::usage_error;
      o.drag_handle = v;
    } else if (a == "--to") {
      if (!(v = next("X,Y pixels"))) return Parsed::usage_error;
      float x = 0, y = 0;
      char tail = 0;
      if (std::sscanf(v, "%f,%f%c", &x, &y, &tail) != 2 || !std::isfinite(x) || !std::isfinite(y)) {
        std::fprintf(stderr, "lrc-demo: bad --to %s (want X,Y in pixels)\n", v);
        return Parsed::usage_error;
      }
      o.drag_to = glm::vec2(x, y);
      o.drag_to_given = true;
    } else if (a == "--grab") {
      if (!(v = next("pivot or vertex"))) return Parsed::usage_error;
      if (std::strcmp(v, "pivot") != 0 && std::strcmp(v, "vertex") != 0) {
        std::fprintf(stderr, "lrc-demo: bad --grab %s (want pivot or vertex)\n", v);
        return Parsed::usage_error;
      }
      o.drag_vertex = std::strcmp(v, "vertex") == 0;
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
  if (!o.drag_handle.empty() != o.drag_to_given) {
    std::fprintf(stderr, "lrc-demo: --drag HANDLE and --to X,Y go together\n");
    return Parsed::usage_error;
  }
  if (!o.drag_handle.empty() && (!o.headless || o.frames < 2)) {
    std::fprintf(stderr,
                 "lrc-demo: --drag is a headless script: it needs --headless and --frames 2 or more\n");
    return Parsed::usage_error;
  }
  return Parsed::run;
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
// Headless: offscreen VkImage render targets, copy to a host buffer, PNG frames.
// ---------------------------------------------------------------------------
int run_headless(const Options& o) {
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (!std::filesystem::is_directory(o.out)) {
    std::fprintf(stderr, "lrc-demo: cannot create output folder %s: %s\n", o.out.c_str(),
                 ec.message().c_str());
    return 1;
  }
  SceneEntry entry = resolve_scene(o, o.scene);
  std::string error;
  std::unique_ptr<Scene> loaded = load_scene(entry.path, entry.name, o.scene_options, error);
  if (!loaded) {
    std::fprintf(stderr, "lrc-demo: %s\n", error.c_str());
    return 1;
  }
  Scene& scene = *loaded;
  if (o.linear) scene.set_blend(lrc::Blend::linear);
  scene.set_iterations(o.iterations);
  int drag_handle = -1;  // the scripted drag's handle
  if (!o.drag_handle.empty()) {
    std::string names;
    for (size_t i = 0; i < scene.handles.size(); ++i) {
      if (scene.handles[i].name == o.drag_handle) drag_handle = int(i);
      names += (names.empty() ? "" : ", ") + scene.handles[i].name;
    }
    if (drag_handle < 0) {
      std::fprintf(stderr, "lrc-demo: --drag %s: scene %s has no such handle (it has: %s)\n",
                   o.drag_handle.c_str(), entry.name.c_str(), names.empty() ? "none" : names.c_str());
      return 1;
    }
  }

  ValidationStats stats;
  VulkanContext ctx;
  char message[512];
  if (!create_instance(ctx, nullptr, 0, o.validate, &stats, message, sizeof message) ||
      !create_device(ctx, VK_NULL_HANDLE, message, sizeof message)) {
    std::fprintf(stderr, "lrc-demo: Vulkan initialisation failed: %s\n", message);
    destroy_context(ctx);
    return 2;
  }
  std::printf("lrc-demo: headless on %s, scene %s (%s)\n", ctx.properties.deviceName, entry.name.c_str(),
              entry.path.c_str());
  if (o.inject_validation_error) make_invalid_vulkan_call(ctx);

  Renderer renderer;
  const VkFormat color_format = VK_FORMAT_R8G8B8A8_SRGB;  // PNG bytes are sRGB-encoded
  create_renderer(ctx, renderer, color_format, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  set_clear_color(renderer);
  if (o.wireframe && !renderer.wireframe)
    std::fprintf(stderr, "lrc-demo: fillModeNonSolid unsupported, no wireframe\n");

  uint32_t render_count = scene.vertex_count();
  MeshBuffers mesh;
  create_mesh_buffers(ctx, mesh, scene.indices(), scene.index_count(), scene.surface.data(), render_count);
  if (const BaseColor& m = scene.material; m.width)
    create_texture(ctx, renderer, mesh.texture, m.rgba.data(), m.width, m.height, m.repeat_u, m.repeat_v);
  MeshBuffers ground;
  create_ground(ctx, ground, scene.centre.x, scene.centre.z, scene.radius, scene.floor_y, scene.footprint.x,
                scene.footprint.y);

  VkExtent2D extent = {o.width, o.height};
  struct Target {
    Image color, depth;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    Buffer readback;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    int pending_frame = -1;
  } targets[kFramesInFlight];
  for (Target& t : targets) {
    create_image(ctx, t.color, extent.width, extent.height, color_format,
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

  Camera camera;
  camera.aspect = float(extent.width) / float(extent.height);
  camera.yaw = scene.camera_yaw;
  camera.pitch = scene.camera_pitch;
  camera_frame(camera, scene.centre, scene.radius);
  gpu::MeshConstants constants = make_constants(scene, camera);
  const glm::vec3 view_direction = glm::normalize(camera.target - camera_eye(camera));
  const float view_w = float(extent.width), view_h = float(extent.height);

  // Where each handle sits in the rest frame (for the frame checker).
  {
    lrc::tools::AtomicFile handles_file(o.out + "/handles.txt");
    if (FILE* f = handles_file.file()) {
      for (const HandleState& h : scene.handles) {
        glm::vec3 p = camera_project(constants.view_projection, h.rest_centroid, float(extent.width),
                                     float(extent.height));
        std::fprintf(f, "%s %.1f %.1f\n", h.name.c_str(), p.x, p.y);
      }
    }
    const std::string problem = handles_file.file() ? handles_file.commit() : handles_file.error();
    if (!problem.empty()) std::fprintf(stderr, "lrc-demo: %s\n", problem.c_str());
  }

  int failures = 0;
  double solve_total = 0.0;
  Drag drag;
  glm::vec2 drag_press(0);
  auto write_frame = [&](Target& t) {
    VK_CHECK(vkWaitForFences(ctx.device, 1, &t.fence, VK_TRUE, UINT64_MAX));
    VK_CHECK(vkResetFences(ctx.device, 1, &t.fence));
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%04d.png", t.pending_frame);
    if (!write_png_rgb((o.out + name).c_str(), extent.width, extent.height,
                       static_cast<const uint8_t*>(t.readback.data)))
      failures++;
    t.pending_frame = -1;
  };

  for (int frame = 0; frame < o.frames; ++frame) {
    int slot = frame % kFramesInFlight;
    Target& t = targets[slot];
    if (t.pending_frame >= 0) write_frame(t);  // the GPU is done with this slot's buffers

    // The scripted drag, through the same calls as the mouse: pressed after frame 0
    // on the handle's pivot (or its vertex nearest the handle's middle on screen),
    // then the cursor moves straight to --to, reached at frame N/2 and held there.
    if (drag_handle >= 0 && frame == 1) {
      scene.read_back_handles();
      const HandleState& h = scene.handles[size_t(drag_handle)];
      glm::vec3 p = camera_project(constants.view_projection, handle_pivot(h), view_w, view_h);
      if (o.drag_vertex && !h.posed_vertices.empty()) {
        glm::vec3 middle(0);
        for (const glm::vec3& x : h.posed_vertices) middle += x / float(h.posed_vertices.size());
        const glm::vec3 m = camera_project(constants.view_projection, middle, view_w, view_h);
        float best = 1e30f;
        for (const glm::vec3& x : h.posed_vertices) {
          const glm::vec3 q = camera_project(constants.view_projection, x, view_w, view_h);
          const float d = std::hypot(q.x - m.x, q.y - m.y);
          if (d < best) best = d, p = q;
        }
      }
      drag_press = glm::vec2(p.x, p.y);
      if (!start_drag(scene, drag, constants.view_projection, view_direction, view_w, view_h, p.x, p.y,
                      kPickPixels) ||
          drag.handle != drag_handle) {
        std::fprintf(stderr, "lrc-demo: --drag %s: a press on its pivot at (%.1f, %.1f) picks %s\n",
                     o.drag_handle.c_str(), double(p.x), double(p.y),
                     drag.handle < 0 ? "no handle" : scene.handles[size_t(drag.handle)].name.c_str());
        failures++;
        drag_handle = -1;
        end_drag(drag);
      }
    }
    if (drag_handle >= 0 && frame >= 1) {
      const int reach = std::max(1, o.frames / 2);
      const glm::vec2 cursor =
          drag_press + (o.drag_to - drag_press) * (float(std::min(frame, reach)) / float(reach));
      move_drag(scene, drag, constants.view_projection, view_w, view_h, cursor.x, cursor.y);
    }

    scene.animate(frame * o.dt);
    if (!scene.pose(static_cast<gpu::DrawVertex*>(mesh.vertices[slot].data), render_count, error)) {
      std::fprintf(stderr, "lrc-demo: frame %d: %s\n", frame, error.c_str());
      failures++;
    }
    solve_total += scene.frame_ms;

    VK_CHECK(vkResetCommandBuffer(t.cmd, 0));
    VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(t.cmd, &begin));
    record_mesh_pass(t.cmd, renderer, t.framebuffer, extent, mesh, &ground, slot, constants, o.wireframe);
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
    t.pending_frame = frame;
  }
  for (int k = 0; k < kFramesInFlight; ++k) {
    Target& t = targets[(o.frames + k) % kFramesInFlight];
    if (t.pending_frame >= 0) write_frame(t);
  }
  std::printf(
      "lrc-demo: wrote %d frames to %s (%u render vertices, %u triangles, %u handles, mean solve %.3f ms, "
      "%s)\n",
      o.frames, o.out.c_str(), render_count, scene.index_count() / 3, unsigned(scene.handles.size()),
      solve_total / o.frames, scene.state_label().c_str());
  if (drag_handle >= 0 && !write_drag_report(o.out + "/drag.txt", scene, drag, drag_press, o.drag_to,
                                             constants.view_projection, view_w, view_h, scene.radius))
    failures++;

  VK_CHECK(vkDeviceWaitIdle(ctx.device));
  for (Target& t : targets) {
    vkDestroyFence(ctx.device, t.fence, nullptr);
    vkFreeCommandBuffers(ctx.device, ctx.command_pool, 1, &t.cmd);
    destroy_buffer(ctx, t.readback);
    vkDestroyFramebuffer(ctx.device, t.framebuffer, nullptr);
    destroy_image(ctx, t.depth);
    destroy_image(ctx, t.color);
  }
  destroy_mesh_buffers(ctx, ground);
  destroy_mesh_buffers(ctx, mesh);
  destroy_renderer(ctx, renderer);
  int validation = finish_validation(ctx, stats);
  destroy_context(ctx);
  if (failures) return 1;
  return validation;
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
  bool toggle_refine = false;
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
// switch to the next scene at 2N/3, quit after N frames, and say when the swapchain
// was recreated.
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
    if (done >= frames) glfwSetWindowShouldClose(window, GLFW_TRUE);
  };
  hooks.swapchain_recreated = [](VkExtent2D extent) {
    std::printf("lrc-demo: swapchain recreated at %ux%u\n", extent.width, extent.height);
  };
  return hooks;
}

int run_windowed(const Options& o) {
  std::vector<SceneEntry> entries;
  int current = 0;
  if (ends_with(o.scene, ".lrc")) entries.push_back(resolve_scene(o, o.scene));
  for (const char* name : kSampleScenes) {
    SceneEntry e = resolve_scene(o, name);
    struct stat st;
    if (stat(e.path.c_str(), &st) == 0) entries.push_back(e);
    if (!ends_with(o.scene, ".lrc") && o.scene == name) current = int(entries.size()) - 1;
  }
  {  // the morph scene, when lrc-morph made its in-betweens
    SceneEntry e = resolve_scene(o, kMorphScene);
    struct stat st;
    if (stat((e.path + "/rotation_000.obj").c_str(), &st) == 0) entries.push_back(e);
    if (o.scene == kMorphScene) current = int(entries.size()) - 1;
  }
  if (entries.empty()) {
    std::fprintf(stderr, "lrc-demo: no scenes: pass an ASSET.lrc or build the samples into %s\n",
                 o.samples.c_str());
    return 1;
  }
  if (current < 0) current = 0;

  if (!glfwInit()) {
    std::fprintf(stderr,
                 "lrc-demo: Vulkan initialisation failed: glfwInit failed (no display? try --headless)\n");
    return 2;
  }
  if (!glfwVulkanSupported()) {
    std::fprintf(stderr, "lrc-demo: Vulkan initialisation failed: GLFW found no Vulkan loader/ICD\n");
    glfwTerminate();
    return 2;
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  GLFWwindow* window = glfwCreateWindow(int(o.width), int(o.height), "lrc-demo", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "lrc-demo: Vulkan initialisation failed: cannot create a window\n");
    glfwTerminate();
    return 2;
  }
  Input input;
  glfwSetWindowUserPointer(window, &input);
  glfwSetFramebufferSizeCallback(window, on_framebuffer_size);
  glfwSetKeyCallback(window, on_key);
  glfwSetMouseButtonCallback(window, on_mouse_button);
  glfwSetScrollCallback(window, on_scroll);

  ValidationStats stats;
  VulkanContext ctx;
  char message[512];
  uint32_t ext_count = 0;
  const char** exts = glfwGetRequiredInstanceExtensions(&ext_count);
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  bool ok = create_instance(ctx, exts, ext_count, o.validate, &stats, message, sizeof message);
  if (ok) {
    VkResult r = glfwCreateWindowSurface(ctx.instance, window, nullptr, &surface);
    if (r != VK_SUCCESS) {
      std::snprintf(message, sizeof message, "glfwCreateWindowSurface failed: %s", vk_result_string(r));
      ok = false;
    }
  }
  if (ok) ok = create_device(ctx, surface, message, sizeof message);
  if (!ok) {
    std::fprintf(stderr, "lrc-demo: Vulkan initialisation failed: %s\n", message);
    if (surface) vkDestroySurfaceKHR(ctx.instance, surface, nullptr);
    destroy_context(ctx);
    glfwDestroyWindow(window);
    glfwTerminate();
    return 2;
  }

  VkSurfaceFormatKHR surface_format = pick_surface_format(ctx, surface);
  Renderer renderer;
  create_renderer(ctx, renderer, surface_format.format, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
  set_clear_color(renderer);
  Swapchain swapchain;
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(window, &fb_w, &fb_h);
  create_swapchain(ctx, renderer, surface, surface_format, uint32_t(fb_w), uint32_t(fb_h), swapchain);

  VkCommandBuffer cmds[kFramesInFlight];
  VkFence fences[kFramesInFlight];
  VkSemaphore acquired[kFramesInFlight];
  {
    VkCommandBufferAllocateInfo alloc = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = ctx.command_pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = kFramesInFlight;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, cmds));
    for (int i = 0; i < kFramesInFlight; ++i) {
      VkFenceCreateInfo fence_info = {VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
      fence_info.flags = VK_FENCE_CREATE_SIGNALED_BIT;
      VK_CHECK(vkCreateFence(ctx.device, &fence_info, nullptr, &fences[i]));
      VkSemaphoreCreateInfo sem_info = {VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
      VK_CHECK(vkCreateSemaphore(ctx.device, &sem_info, nullptr, &acquired[i]));
    }
  }

  std::unique_ptr<Scene> scene;
  MeshBuffers mesh, ground;
  Camera camera;
  auto load = [&](int index) -> bool {
    VK_CHECK(vkDeviceWaitIdle(ctx.device));
    destroy_mesh_buffers(ctx, mesh);
    destroy_mesh_buffers(ctx, ground);
    scene.reset();
    std::string error;
    // --clip and --source belong to the scene asked for; the other scenes play their defaults.
    SceneOptions options = o.scene_options;
    if (entries[index].path != resolve_scene(o, o.scene).path) options.clip.clear(), options.source.clear();
    if (!(scene = load_scene(entries[index].path, entries[index].name, options, error))) {
      std::fprintf(stderr, "lrc-demo: %s\n", error.c_str());
      return false;
    }
    if (o.linear) scene->set_blend(lrc::Blend::linear);
    scene->set_iterations(o.iterations);
    end_drag(input.drag);
    create_mesh_buffers(ctx, mesh, scene->indices(), scene->index_count(), scene->surface.data(),
                        scene->vertex_count());
    if (const BaseColor& m = scene->material; m.width)
      create_texture(ctx, renderer, mesh.texture, m.rgba.data(), m.width, m.height, m.repeat_u, m.repeat_v);
    create_ground(ctx, ground, scene->centre.x, scene->centre.z, scene->radius, scene->floor_y,
                  scene->footprint.x, scene->footprint.y);
    camera = Camera{};
    camera.aspect = float(swapchain.extent.width) / float(std::max(1u, swapchain.extent.height));
    camera.yaw = scene->camera_yaw;
    camera.pitch = scene->camera_pitch;
    camera_frame(camera, scene->centre, scene->radius);
    current = index;
    return true;
  };
  int exit_code = 0;
  if (!load(current)) exit_code = 1;
  const FrameHooks hooks = o.frames_given ? smoke_test_hooks(o, window, input) : FrameHooks{};

  bool wireframe = o.wireframe, paused = false;
  double anim_time = 0.0, last = glfwGetTime(), title_time = 0.0, solve_accum = 0.0;
  int solve_frames = 0;
  uint64_t frame_index = 0;
  while (exit_code == 0 && !glfwWindowShouldClose(window)) {
    glfwPollEvents();
    double now = glfwGetTime(), dt = now - last;
    last = now;
    if (!paused) anim_time += dt;

    // Input.
    if (input.key_scene >= 0 && input.key_scene < int(entries.size())) {
      if (!load(input.key_scene)) exit_code = 1;
      anim_time = 0.0;
    }
    if (input.next_scene) {
      if (!load((current + 1) % int(entries.size()))) exit_code = 1;
      anim_time = 0.0;
    }
    if (exit_code) break;
    input.key_scene = -1;
    input.next_scene = false;
    if (input.toggle_wire) wireframe = !wireframe && renderer.wireframe;
    if (input.toggle_pause) paused = !paused;
    if (input.toggle_blend) scene->toggle_blend();
    if (input.toggle_refine) scene->toggle_refinement();
    if (input.reset) {
      for (HandleState& h : scene->handles) h.dragged = false;
      end_drag(input.drag);
      camera_frame(camera, scene->centre, scene->radius);
    }
    input.toggle_wire = input.toggle_pause = input.toggle_blend = input.reset = input.toggle_refine = false;
    if (input.scroll != 0.0f) camera_zoom(camera, input.scroll);
    input.scroll = 0.0f;

    double mx, my;
    glfwGetCursorPos(window, &mx, &my);
    int win_w, win_h;
    glfwGetWindowSize(window, &win_w, &win_h);
    float sx = win_w ? float(swapchain.extent.width) / float(win_w) : 1.0f;  // window -> framebuffer pixels
    float sy = win_h ? float(swapchain.extent.height) / float(win_h) : 1.0f;
    glm::mat4 vp = camera_projection(camera) * camera_view(camera);
    float fw = float(swapchain.extent.width), fh = float(swapchain.extent.height);
    if (input.script_press && !scene->handles.empty()) {  // the smoke test's press on handle 0's pivot
      const glm::vec3 p = camera_project(vp, handle_pivot(scene->handles[0]), fw, fh);
      input.script_x = double(p.x / sx);
      input.script_y = double(p.y / sy);
      input.script_cursor = input.pressed = true;
    }
    input.script_press = false;
    if (input.script_cursor) {
      mx = input.script_x;
      my = input.script_y;
    }
    float px = float(mx) * sx, py = float(my) * sy;
    if (input.pressed) {
      const glm::vec3 view_direction = glm::normalize(camera.target - camera_eye(camera));
      if (!start_drag(*scene, input.drag, vp, view_direction, fw, fh, px, py, kPickPixels * sx))
        input.orbiting = true;  // left drag on empty space orbits too
      input.pressed = false;
    }
    if (input.released && input.script_cursor &&
        input.drag.handle >= 0) {  // the smoke test's drag: report it
      const HandleState& h = scene->handles[size_t(input.drag.handle)];
      const glm::vec3 p = camera_project(vp, handle_pivot(h), fw, fh);
      const bool landed = std::hypot(p.x - px, p.y - py) <= 1.0f;
      std::printf("lrc-demo: windowed drag of %s %s: its pivot at (%.1f, %.1f), the cursor at (%.1f, %.1f)\n",
                  h.name.c_str(), landed ? "landed" : "failed", double(p.x), double(p.y), double(px),
                  double(py));
    }
    if (input.released) {
      input.script_cursor = false;
      end_drag(input.drag);  // the handle stays where it was left
      input.orbiting = false;
      input.released = false;
    }
    if (input.drag.handle >= 0) {
      move_drag(*scene, input.drag, vp, fw, fh, px, py);
    } else if (input.orbiting) {
      camera_orbit(camera, float(mx - input.mouse_x), float(my - input.mouse_y));
    }
    input.mouse_x = mx;
    input.mouse_y = my;

    // Resize / minimise.
    if (input.resized) {
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      while ((fb_w == 0 || fb_h == 0) && !glfwWindowShouldClose(window)) {
        glfwWaitEvents();
        glfwGetFramebufferSize(window, &fb_w, &fb_h);
      }
      VK_CHECK(vkDeviceWaitIdle(ctx.device));
      create_swapchain(ctx, renderer, surface, surface_format, uint32_t(fb_w), uint32_t(fb_h), swapchain);
      camera.aspect = float(swapchain.extent.width) / float(std::max(1u, swapchain.extent.height));
      input.resized = false;
      if (hooks.swapchain_recreated) hooks.swapchain_recreated(swapchain.extent);
    }

    int slot = int(frame_index % kFramesInFlight);
    VK_CHECK(vkWaitForFences(ctx.device, 1, &fences[slot], VK_TRUE, UINT64_MAX));
    uint32_t image_index = 0;
    VkResult acquire = vkAcquireNextImageKHR(ctx.device, swapchain.swapchain, UINT64_MAX, acquired[slot],
                                             VK_NULL_HANDLE, &image_index);
    if (acquire == VK_ERROR_OUT_OF_DATE_KHR) {
      input.resized = true;
      continue;
    }
    if (acquire != VK_SUCCESS && acquire != VK_SUBOPTIMAL_KHR) VK_CHECK(acquire);
    VK_CHECK(vkResetFences(ctx.device, 1, &fences[slot]));

    // The engine part: handle transforms -> PoseJob -> this frame's vertex buffer.
    scene->animate(float(anim_time));
    std::string pose_error;
    if (!scene->pose(static_cast<gpu::DrawVertex*>(mesh.vertices[slot].data), scene->vertex_count(),
                     pose_error))
      std::fprintf(stderr, "lrc-demo: %s\n", pose_error.c_str());
    solve_accum += scene->frame_ms;
    solve_frames++;

    gpu::MeshConstants constants = make_constants(*scene, camera);
    VkCommandBuffer cmd = cmds[slot];
    VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    record_mesh_pass(cmd, renderer, swapchain.framebuffers[image_index], swapchain.extent, mesh, &ground,
                     slot, constants, wireframe);
    VK_CHECK(vkEndCommandBuffer(cmd));

    VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSubmitInfo submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.waitSemaphoreCount = 1;
    submit.pWaitSemaphores = &acquired[slot];
    submit.pWaitDstStageMask = &wait_stage;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    submit.signalSemaphoreCount = 1;
    submit.pSignalSemaphores = &swapchain.render_done[image_index];
    VK_CHECK(vkQueueSubmit(ctx.queue, 1, &submit, fences[slot]));
    VkPresentInfoKHR present = {VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    present.waitSemaphoreCount = 1;
    present.pWaitSemaphores = &swapchain.render_done[image_index];
    present.swapchainCount = 1;
    present.pSwapchains = &swapchain.swapchain;
    present.pImageIndices = &image_index;
    VkResult presented = vkQueuePresentKHR(ctx.queue, &present);
    if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR)
      input.resized = true;
    else if (presented != VK_SUCCESS)
      VK_CHECK(presented);
    frame_index++;
    if (hooks.after_frame) hooks.after_frame(frame_index);

    if (now - title_time > 0.25) {
      char title[320];
      std::snprintf(title, sizeof title,
                    "lrc-demo | %s [%d/%zu] | %u verts, %u tris, %u handles | %s %.3f ms | %s%s%s | "
                    "1-5/N scenes, drag handles, I refine, W wire, B blend, Space pause, R release",
                    scene->name.c_str(), current + 1, entries.size(), scene->vertex_count(),
                    scene->index_count() / 3, unsigned(scene->handles.size()), scene->timing_label(),
                    solve_frames ? solve_accum / solve_frames : 0.0, scene->state_label().c_str(),
                    wireframe ? " | wire" : "", paused ? " | paused" : "");
      glfwSetWindowTitle(window, title);
      title_time = now;
      solve_accum = 0.0;
      solve_frames = 0;
    }
  }

  VK_CHECK(vkDeviceWaitIdle(ctx.device));
  destroy_mesh_buffers(ctx, mesh);
  destroy_mesh_buffers(ctx, ground);
  scene.reset();
  for (int i = 0; i < kFramesInFlight; ++i) {
    vkDestroyFence(ctx.device, fences[i], nullptr);
    vkDestroySemaphore(ctx.device, acquired[i], nullptr);
  }
  vkFreeCommandBuffers(ctx.device, ctx.command_pool, kFramesInFlight, cmds);
  destroy_swapchain(ctx, swapchain);
  destroy_renderer(ctx, renderer);
  vkDestroySurfaceKHR(ctx.instance, surface, nullptr);
  int validation = finish_validation(ctx, stats);
  destroy_context(ctx);
  glfwDestroyWindow(window);
  glfwTerminate();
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
