// lrc_check_frames DIR --frames N [--changed] [--drag] [--differs OTHER_DIR]
//                  [--against OTHER_DIR --at A+B [--calm C]] [--copies]: checks
// lrc-demo's headless output.
//   * every frame_XXXX.png exists, and is not blank: at least 2% of its pixels
//     differ from the background (the corner pixel) and some pixel is lit
//     (brighter than the background);
//   * the last (bent) frame differs from frame 0 (the rest pose) around at least
//     one handle: DIR/handles.txt lists each handle's rest position in pixels;
//   * with --changed (scenes without handles, e.g. the morph playback) instead: the
//     last frame differs from frame 0 in at least 1% of the pixels;
//   * with --drag (a run with --drag HANDLE --to X,Y), DIR/drag.txt: the grabbed
//     point (the pivot target pivot + t, or the grabbed vertex as posed) projects
//     within 1 pixel of the --to pixel and stayed in the plane facing the camera,
//     the PoseJob output carried the handle rigidly about its pivot target (so the
//     pivot landed where the translation said), the handle
//     moved on screen, the last frame differs from the rest frame around the
//     handle's rest and posed centroids, and not around the other handles (the
//     drag moves its own limb only: run it with --dt 0);
//   * with --differs OTHER_DIR: the last frame differs from OTHER_DIR's last frame
//     in at least 0.2% of the pixels (e.g. refined against one-shot);
//   * with --against OTHER_DIR --at A+B [--calm C] (the same scene and camera drawn
//     two ways, e.g. a skinned clip by lrc and by linear blend skinning): frame 0
//     (the rest pose) of both is the same picture (at most 0.2% of the pixels
//     differ), the last frames differ in at least 5% of a window around the midpoint
//     of handles A and B (DIR/handles.txt: where the twist is), and, with --calm,
//     in at most 1% of the window around handle C (where both are at rest);
//   * with --copies (lrc-demo --skinning all: lrc, DQS and LBS side by side): each
//     copy's label (handles.txt "label@LRC", "label@DQS", "label@LBS") is drawn in
//     frame 0 (at least 5% of the window around it in the labels' flat grey), and
//     the last frame differs from frame 0 around a handle of each copy ("ROI/HANDLE",
//     "dqs@ROI/HANDLE", "lbs@ROI/HANDLE"): every copy is drawn and posed.
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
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

int difference(const uint8_t* a, const uint8_t* b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

std::string frame_path(const std::string& dir, int i) {
  char name[64];
  std::snprintf(name, sizeof name, "/frame_%04d.png", i);
  return dir + name;
}

// Pixels within `radius` of (cx, cy) whose colour differs between a and b, and how many were looked at.
size_t changed_around(const Picture& a, const Picture& b, float cx, float cy, int radius, size_t& window) {
  size_t changed = 0;
  window = 0;
  for (int y = int(cy) - radius; y <= int(cy) + radius; ++y)
    for (int x = int(cx) - radius; x <= int(cx) + radius; ++x) {
      if (x < 0 || y < 0 || x >= int(a.width) || y >= int(a.height)) continue;
      window++;
      if (difference(a.at(x, y), b.at(x, y)) > 24) changed++;
    }
  return changed;
}

struct HandleMark {
  std::string name;
  float x = 0, y = 0;
};

// DIR/drag.txt: "key value..." lines; the numbers of each key.
bool read_drag(const std::string& path, std::string& handle,
               std::map<std::string, std::vector<float>>& values) {
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) {
    std::fprintf(stderr, "check_frames: %s missing\n", path.c_str());
    return false;
  }
  char line[512];
  while (std::fgets(line, sizeof line, f)) {
    char key[64], rest[448];
    if (std::sscanf(line, "%63s %447[^\n]", key, rest) != 2) continue;
    if (std::string(key) == "handle") {
      handle = rest;
      continue;
    }
    std::vector<float>& v = values[key];
    float a = 0, b = 0;
    int n = std::sscanf(rest, "%f %f", &a, &b);
    if (n >= 1) v.push_back(a);
    if (n >= 2) v.push_back(b);
  }
  std::fclose(f);
  return true;
}

// The --drag checks (see the top of the file); the number of failures.
int check_drag(const std::string& dir, const Picture& rest, const Picture& last,
               const std::vector<HandleMark>& marks, int radius) {
  std::string handle;
  std::map<std::string, std::vector<float>> v;
  if (!read_drag(dir + "/drag.txt", handle, v)) return 1;
  for (const char* key : {"target", "pivot", "grabbed", "rest_centroid", "centroid"})
    if (v[key].size() != 2) {
      std::fprintf(stderr, "check_frames: drag.txt has no \"%s X Y\" line\n", key);
      return 1;
    }
  for (const char* key : {"depth", "rigid"})
    if (v[key].size() != 1) {
      std::fprintf(stderr, "check_frames: drag.txt has no \"%s VALUE\" line\n", key);
      return 1;
    }
  int failures = 0;
  const float miss = std::hypot(v["grabbed"][0] - v["target"][0], v["grabbed"][1] - v["target"][1]);
  std::printf("drag %s: the grabbed point is %.2f px from the cursor, depth %.2g, rigid %.2g\n",
              handle.c_str(), double(miss), double(v["depth"][0]), double(v["rigid"][0]));
  if (!(miss <= 1.0f)) {
    std::fprintf(stderr, "check_frames: the grabbed point is %.2f px from the cursor\n", double(miss));
    failures++;
  }
  if (!(std::fabs(v["depth"][0]) <= 1e-4f)) {
    std::fprintf(stderr, "check_frames: the drag left the plane facing the camera (depth %g)\n",
                 double(v["depth"][0]));
    failures++;
  }
  if (!(v["rigid"][0] <= 1e-4f)) {
    std::fprintf(stderr, "check_frames: the posed handle is not rigid about its target pivot (%g)\n",
                 double(v["rigid"][0]));
    failures++;
  }
  const float moved =
      std::hypot(v["centroid"][0] - v["rest_centroid"][0], v["centroid"][1] - v["rest_centroid"][1]);
  std::printf("drag %s: centroid moved %.1f px\n", handle.c_str(), double(moved));
  if (!(moved >= 5.0f)) {
    std::fprintf(stderr, "check_frames: the dragged handle moved only %.1f px\n", double(moved));
    failures++;
  }
  const float spots[2][2] = {{v["rest_centroid"][0], v["rest_centroid"][1]},
                             {v["centroid"][0], v["centroid"][1]}};
  for (const auto& spot : spots) {
    size_t window = 0;
    const size_t changed = changed_around(rest, last, spot[0], spot[1], radius, window);
    std::printf("drag %s: around (%.0f, %.0f) %zu of %zu pixels changed\n", handle.c_str(), double(spot[0]),
                double(spot[1]), changed, window);
    if (!(window && changed >= std::max<size_t>(8, window / 20))) {
      std::fprintf(stderr,
                   "check_frames: the last frame hardly differs from the rest frame around (%.0f, %.0f)\n",
                   double(spot[0]), double(spot[1]));
      failures++;
    }
  }
  // The other handles stay at rest (with --dt 0): their neighbourhoods do not change,
  // unless the dragged limb passes through them.
  for (const HandleMark& m : marks) {
    if (m.name == handle) continue;
    bool near_drag = false;
    for (const auto& spot : spots)
      near_drag = near_drag || std::hypot(m.x - spot[0], m.y - spot[1]) < 3.0f * radius;
    near_drag = near_drag || std::hypot(m.x - v["target"][0], m.y - v["target"][1]) < 3.0f * radius;
    if (near_drag) continue;
    size_t window = 0;
    const size_t changed = changed_around(rest, last, m.x, m.y, radius, window);
    std::printf("drag %s: other handle %s at (%.0f, %.0f): %zu of %zu pixels changed\n", handle.c_str(),
                m.name.c_str(), double(m.x), double(m.y), changed, window);
    if (changed > window / 100) {
      std::fprintf(stderr, "check_frames: the drag of %s changed the frame around %s\n", handle.c_str(),
                   m.name.c_str());
      failures++;
    }
  }
  return failures;
}

size_t changed_pixels(const Picture& a, const Picture& b) {
  size_t changed = 0;
  for (uint32_t y = 0; y < a.height; ++y)
    for (uint32_t x = 0; x < a.width; ++x)
      if (difference(a.at(x, y), b.at(x, y)) > 24) changed++;
  return changed;
}

const HandleMark* find_mark(const std::vector<HandleMark>& marks, const std::string& name) {
  for (const HandleMark& m : marks)
    if (m.name == name) return &m;
  std::fprintf(stderr, "check_frames: handles.txt has no handle %s\n", name.c_str());
  return nullptr;
}

// The --against checks (see the top of the file); the number of failures.
int check_against(const std::string& other, const std::string& at, const std::string& calm,
                  const std::vector<Picture>& pics, const std::vector<HandleMark>& marks, int radius) {
  Picture rest, last;
  const int frames = int(pics.size());
  if (!read_png(frame_path(other, 0), rest) || !read_png(frame_path(other, frames - 1), last)) return 1;
  if (rest.width != pics[0].width || rest.height != pics[0].height || last.width != rest.width ||
      last.height != rest.height) {
    std::fprintf(stderr, "check_frames: %s has another frame size\n", other.c_str());
    return 1;
  }
  int failures = 0;
  const double rest_fraction = double(changed_pixels(pics[0], rest)) / (double(rest.width) * rest.height);
  std::printf("against %s: frame 0 differs in %.3f%% of the pixels\n", other.c_str(), 100 * rest_fraction);
  if (rest_fraction > 0.002) {
    std::fprintf(stderr, "check_frames: frame 0 (the rest pose) differs from %s's\n", other.c_str());
    failures++;
  }
  const size_t plus = at.find('+');
  const HandleMark* a = find_mark(marks, at.substr(0, plus));
  const HandleMark* b = plus == std::string::npos ? nullptr : find_mark(marks, at.substr(plus + 1));
  if (!a || !b) return failures + 1;
  size_t window = 0;
  const float mx = 0.5f * (a->x + b->x), my = 0.5f * (a->y + b->y);
  const size_t changed = changed_around(pics[frames - 1], last, mx, my, radius, window);
  std::printf(
      "against %s: between %s and %s, around (%.0f, %.0f), %zu of %zu pixels differ in the last frame\n",
      other.c_str(), a->name.c_str(), b->name.c_str(), double(mx), double(my), changed, window);
  if (!(window && changed >= window / 20)) {
    std::fprintf(stderr, "check_frames: the last frame hardly differs from %s's between %s and %s\n",
                 other.c_str(), a->name.c_str(), b->name.c_str());
    failures++;
  }
  if (!calm.empty()) {
    const HandleMark* c = find_mark(marks, calm);
    if (!c) return failures + 1;
    const size_t calm_changed = changed_around(pics[frames - 1], last, c->x, c->y, radius, window);
    std::printf("against %s: around %s, %zu of %zu pixels differ in the last frame\n", other.c_str(),
                c->name.c_str(), calm_changed, window);
    if (calm_changed > window / 100) {
      std::fprintf(stderr, "check_frames: the last frame differs from %s's around %s too\n", other.c_str(),
                   c->name.c_str());
      failures++;
    }
  }
  return failures;
}

// A pixel of a label: lrc-demo draws them flat in linear 0.75 grey, sRGB 225.
bool label_pixel(const uint8_t* c) {
  return std::abs(c[0] - 225) <= 6 && std::abs(c[1] - 225) <= 6 && std::abs(c[2] - 225) <= 6;
}

// The --copies checks (see the top of the file); the number of failures.
int check_copies(const Picture& rest, const Picture& last, const std::vector<HandleMark>& marks, int radius) {
  int failures = 0;
  for (const char* label : {"label@LRC", "label@DQS", "label@LBS"}) {
    const HandleMark* m = find_mark(marks, label);
    if (!m) {
      failures++;
      continue;
    }
    size_t window = 0, grey = 0;
    for (int y = int(m->y) - radius; y <= int(m->y) + radius; ++y)
      for (int x = int(m->x) - radius; x <= int(m->x) + radius; ++x) {
        if (x < 0 || y < 0 || x >= int(rest.width) || y >= int(rest.height)) continue;
        window++;
        if (label_pixel(rest.at(x, y))) grey++;
      }
    std::printf("copies: %s at (%.0f, %.0f): %zu of %zu pixels in the label grey\n", label, double(m->x),
                double(m->y), grey, window);
    if (!(window && grey >= window / 20)) {
      std::fprintf(stderr, "check_frames: no label %s drawn\n", label);
      failures++;
    }
  }
  for (const std::string prefix : {"", "dqs@", "lbs@"}) {
    double most = 0.0;  // the largest changed fraction of a window around one of the copy's handles
    for (const HandleMark& m : marks) {
      const bool prefixed = m.name.find('@') != std::string::npos;
      if (prefix.empty() ? prefixed : m.name.compare(0, prefix.size(), prefix) != 0) continue;
      size_t window = 0;
      const size_t changed = changed_around(rest, last, m.x, m.y, radius, window);
      if (window) most = std::max(most, double(changed) / double(window));
    }
    const char* copy = prefix.empty() ? "lrc" : prefix == "dqs@" ? "DQS" : "LBS";
    std::printf("copies: the %s copy: up to %.1f%% of the window around a handle changed\n", copy,
                100 * most);
    if (!(most >= 0.05)) {
      std::fprintf(stderr, "check_frames: the %s copy does not move around any handle\n", copy);
      failures++;
    }
  }
  return failures;
}

// Frame i is not blank: at least 2% of its pixels differ from the background (the
// corner pixel) and some are lit (brighter than it). 1 if it is blank.
int check_not_blank(const Picture& p, int i) {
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
    return 1;
  }
  return 0;
}

// The --differs check: the last frame (`last`, `ours`) differs from OTHER_DIR's in
// at least 0.2% of the pixels; 1 if not.
int check_differs(const std::string& other, int last, const Picture& ours) {
  Picture theirs;
  if (!read_png(frame_path(other, last), theirs)) return 1;
  if (theirs.width != ours.width || theirs.height != ours.height) {
    std::fprintf(stderr, "check_frames: %s has another frame size\n", other.c_str());
    return 1;
  }
  const size_t changed = changed_pixels(ours, theirs);
  const double fraction = double(changed) / (double(ours.width) * ours.height);
  std::printf("last frame: %.2f%% of the pixels differ from %s's\n", 100 * fraction, other.c_str());
  if (fraction < 0.002) {
    std::fprintf(stderr, "check_frames: the last frame does not differ from %s's\n", other.c_str());
    return 1;
  }
  return 0;
}

// The command line after DIR --frames N.
struct Args {
  bool changed = false, drag = false, copies = false;
  std::string other, against, at, calm;
};

bool parse_args(int argc, char** argv, Args& o) {
  if (argc < 4 || std::string(argv[2]) != "--frames") return false;
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--changed")
      o.changed = true;
    else if (a == "--drag")
      o.drag = true;
    else if (a == "--copies")
      o.copies = true;
    else if (a == "--differs" && i + 1 < argc)
      o.other = argv[++i];
    else if (a == "--against" && i + 1 < argc)
      o.against = argv[++i];
    else if (a == "--at" && i + 1 < argc)
      o.at = argv[++i];
    else if (a == "--calm" && i + 1 < argc)
      o.calm = argv[++i];
    else
      return false;
  }
  return o.against.empty() == o.at.empty() && (!o.against.empty() || o.calm.empty());
}

// DIR/handles.txt: each mark and how many of them (`handles`) changed visibly
// (`moved`) between the rest and the bent frame; false when the file is missing.
bool read_handles(const std::string& dir, const Picture& rest, const Picture& bent, int radius,
                  std::vector<HandleMark>& marks, int& handles, int& moved) {
  FILE* f = std::fopen((dir + "/handles.txt").c_str(), "r");
  if (!f) {
    std::fprintf(stderr, "check_frames: %s/handles.txt missing\n", dir.c_str());
    return false;
  }
  char name[256];
  float hx, hy;
  while (std::fscanf(f, "%255s %f %f", name, &hx, &hy) == 3) {
    handles++;
    marks.push_back({name, hx, hy});
    size_t window = 0;
    const size_t changed = changed_around(rest, bent, hx, hy, radius, window);
    std::printf("handle %s at (%.0f, %.0f): %zu of %zu pixels changed\n", name, hx, hy, changed, window);
    if (window && changed >= std::max<size_t>(8, window / 50)) moved++;
  }
  std::fclose(f);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  if (!parse_args(argc, argv, args)) {
    std::fprintf(stderr,
                 "usage: lrc_check_frames DIR --frames N [--changed] [--drag] [--differs OTHER_DIR]\n"
                 "                        [--against OTHER_DIR --at A+B [--calm C]] [--copies]\n");
    return 2;
  }
  const bool changed_mode = args.changed, drag_mode = args.drag, copies_mode = args.copies;
  const std::string &other = args.other, &against = args.against, &at = args.at, &calm = args.calm;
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
    failures += check_not_blank(p, i);
  }

  if (!other.empty()) failures += check_differs(other, frames - 1, pics[frames - 1]);

  if (changed_mode) {
    const Picture& first = pics[0];
    const Picture& last = pics[frames - 1];
    const size_t changed = changed_pixels(first, last);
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

  const Picture& rest = pics[0];
  const Picture& bent = pics[frames - 1];
  const int radius = std::max(10, int(0.05 * std::min(rest.width, rest.height)));
  std::vector<HandleMark> marks;
  int handles = 0, moved = 0;
  if (!read_handles(dir, rest, bent, radius, marks, handles, moved)) return 1;
  if (handles == 0) {
    std::fprintf(stderr, "check_frames: no handles listed\n");
    failures++;
  } else if (moved == 0) {
    std::fprintf(stderr,
                 "check_frames: the last frame does not differ from the rest frame around any handle\n");
    failures++;
  }
  if (drag_mode) failures += check_drag(dir, rest, bent, marks, radius);
  if (!against.empty()) failures += check_against(against, at, calm, pics, marks, radius);
  if (copies_mode) failures += check_copies(rest, bent, marks, radius);
  if (failures) return 1;
  std::printf("check_frames: %d frames ok, %d of %d handles visibly moved%s%s%s\n", frames, moved, handles,
              drag_mode ? ", the drag landed" : "",
              against.empty() ? "" : ", the two ways differ where they should",
              copies_mode ? ", each copy labelled and posed" : "");
  return 0;
}
