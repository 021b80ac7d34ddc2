// lrc_check_frames DIR --frames N [--changed]: checks lrc-demo's headless output.
//   * every frame_XXXX.png exists, and is not blank: at least 2% of its pixels
//     differ from the background (the corner pixel) and some pixel is lit
//     (brighter than the background);
//   * the last (bent) frame differs from frame 0 (the rest pose) around at least
//     one handle: DIR/handles.txt lists each handle's rest position in pixels;
//   * with --changed (scenes without handles, e.g. the morph playback) instead: the
//     last frame differs from frame 0 in at least 1% of the pixels.
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

struct Picture {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgb;
  const uint8_t* at(uint32_t x, uint32_t y) const { return &rgb[(size_t(y) * width + x) * 3]; }
};

bool read_png(const std::string& path, Picture& pic) {
  png_image image = {};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    std::fprintf(stderr, "check_frames: cannot read %s: %s\n", path.c_str(), image.message);
    return false;
  }
  image.format = PNG_FORMAT_RGB;
  pic.width = image.width;
  pic.height = image.height;
  pic.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pic.rgb.data(), 0, nullptr)) {
    std::fprintf(stderr, "check_frames: cannot decode %s: %s\n", path.c_str(), image.message);
    return false;
  }
  return true;
}

int difference(const uint8_t* a, const uint8_t* b) { return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]); }

std::string frame_path(const std::string& dir, int i) {
  char name[64];
  std::snprintf(name, sizeof name, "/frame_%04d.png", i);
  return dir + name;
}

}  // namespace

int main(int argc, char** argv) {
  bool changed_mode = argc == 5 && std::string(argv[4]) == "--changed";
  if ((argc != 4 && !changed_mode) || std::string(argv[2]) != "--frames") {
    std::fprintf(stderr, "usage: lrc_check_frames DIR --frames N [--changed]\n");
    return 2;
  }
  std::string dir = argv[1];
  int frames = std::atoi(argv[3]);
  if (frames < 2) {
    std::fprintf(stderr, "check_frames: need at least 2 frames\n");
    return 2;
  }
  std::vector<Picture> pics(frames);
  int failures = 0;
  for (int i = 0; i < frames; ++i) {
    if (!read_png(frame_path(dir, i), pics[i])) return 1;
    const Picture& p = pics[i];
    if (p.width != pics[0].width || p.height != pics[0].height) {
      std::fprintf(stderr, "check_frames: frame %d has another size\n", i);
      return 1;
    }
    const uint8_t* background = p.at(0, 0);
    int bg_luma = background[0] + background[1] + background[2];
    size_t covered = 0, lit = 0;
    for (uint32_t y = 0; y < p.height; ++y)
      for (uint32_t x = 0; x < p.width; ++x) {
        const uint8_t* c = p.at(x, y);
        if (difference(c, background) > 12) covered++;
        if (c[0] + c[1] + c[2] > bg_luma + 60) lit++;
      }
    double coverage = double(covered) / (double(p.width) * p.height);
    std::printf("frame %d: %.1f%% covered, %zu lit pixels\n", i, 100 * coverage, lit);
    if (coverage < 0.02 || lit < 20) {
      std::fprintf(stderr, "check_frames: frame %d is blank (coverage %.3f, lit %zu)\n", i, coverage, lit);
      failures++;
    }
  }

  if (changed_mode) {
    const Picture& first = pics[0];
    const Picture& last = pics[frames - 1];
    size_t changed = 0;
    for (uint32_t y = 0; y < first.height; ++y)
      for (uint32_t x = 0; x < first.width; ++x)
        if (difference(first.at(x, y), last.at(x, y)) > 24) changed++;
    double fraction = double(changed) / (double(first.width) * first.height);
    std::printf("last frame: %.2f%% of the pixels differ from frame 0\n", 100 * fraction);
    if (fraction < 0.01) {
      std::fprintf(stderr, "check_frames: the last frame does not differ from frame 0\n");
      failures++;
    }
    if (failures) return 1;
    std::printf("check_frames: %d frames ok, the last differs from the first\n", frames);
    return 0;
  }

  FILE* f = std::fopen((dir + "/handles.txt").c_str(), "r");
  if (!f) {
    std::fprintf(stderr, "check_frames: %s/handles.txt missing\n", dir.c_str());
    return 1;
  }
  const Picture& rest = pics[0];
  const Picture& bent = pics[frames - 1];
  int radius = std::max(10, int(0.05 * std::min(rest.width, rest.height)));
  char name[256];
  float hx, hy;
  int handles = 0, moved = 0;
  size_t total_changed = 0;
  while (std::fscanf(f, "%255s %f %f", name, &hx, &hy) == 3) {
    handles++;
    size_t changed = 0, window = 0;
    for (int y = int(hy) - radius; y <= int(hy) + radius; ++y)
      for (int x = int(hx) - radius; x <= int(hx) + radius; ++x) {
        if (x < 0 || y < 0 || x >= int(rest.width) || y >= int(rest.height)) continue;
        window++;
        if (difference(rest.at(x, y), bent.at(x, y)) > 24) changed++;
      }
    std::printf("handle %s at (%.0f, %.0f): %zu of %zu pixels changed\n", name, hx, hy, changed, window);
    total_changed += changed;
    if (window && changed >= std::max<size_t>(8, window / 50)) moved++;
  }
  std::fclose(f);
  if (handles == 0) {
    std::fprintf(stderr, "check_frames: no handles listed\n");
    failures++;
  } else if (moved == 0) {
    std::fprintf(stderr, "check_frames: the last frame does not differ from the rest frame around any handle\n");
    failures++;
  }
  if (failures) return 1;
  std::printf("check_frames: %d frames ok, %d of %d handles visibly moved\n", frames, moved, handles);
  return 0;
}
