#include "morph_scene.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

std::string location(const std::string& path, size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

// Splits on spaces/tabs.
std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool parse_float(const std::string& s, float& value) {
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v) || std::fabs(v) > 1e30)
    return false;
  value = float(v);
  return true;
}

bool parse_index(const std::string& s, unsigned long& value) {
  if (s.empty() || s.size() > 10) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  value = std::strtoul(s.c_str(), nullptr, 10);
  return value >= 1;
}

// Area-weighted vertex normals (the face cross product is twice the area).
void compute_normals(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& indices,
                     std::vector<glm::vec3>& n) {
  n.assign(p.size(), glm::vec3(0));
  for (size_t f = 0; f + 2 < indices.size(); f += 3) {
    uint32_t a = indices[f], b = indices[f + 1], c = indices[f + 2];
    glm::vec3 w = glm::cross(p[b] - p[a], p[c] - p[a]);
    n[a] += w;
    n[b] += w;
    n[c] += w;
  }
  for (glm::vec3& v : n) {
    float l = glm::length(v);
    v = l > 1e-20f ? v / l : glm::vec3(0, 1, 0);
  }
}

std::string frame_path(const std::string& dir, const char* kind, int k) {
  char name[64];
  std::snprintf(name, sizeof name, "/%s_%03d.obj", kind, k);
  return dir + name;
}

bool file_exists(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f) std::fclose(f);
  return f != nullptr;
}

// Loads kind_000.obj ... kind_{count-1}.obj (count = 0: as many as exist), all with
// the connectivity `indices` (filled from the first file when empty).
bool load_sequence(const std::string& dir, const char* kind, int count,
                   std::vector<std::vector<glm::vec3>>& frames, std::vector<uint32_t>& indices,
                   std::string& error) {
  for (int k = 0; count == 0 ? file_exists(frame_path(dir, kind, k)) : k < count; ++k) {
    std::string path = frame_path(dir, kind, k);
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> faces;
    if (!read_obj_triangles(path, positions, faces, error)) return false;
    if (indices.empty()) indices = faces;
    if (faces != indices || (!frames.empty() && positions.size() != frames[0].size())) {
      error = path + ": not the connectivity of " + frame_path(dir, "rotation", 0) + " (" +
              std::to_string(positions.size()) + " vertices, " + std::to_string(faces.size() / 3) +
              " triangles)";
      return false;
    }
    frames.push_back(std::move(positions));
  }
  return true;
}

}  // namespace

bool read_obj_triangles(const std::string& path, std::vector<glm::vec3>& positions,
                        std::vector<uint32_t>& indices, std::string& error) {
  positions.clear();
  indices.clear();
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  std::vector<unsigned long> raw;  // 1-based, checked against the vertex count at the end
  std::vector<size_t> raw_line;
  std::string line;
  size_t line_number = 0;
  bool ok = true;
  for (bool more = true; more && ok;) {
    line.clear();
    int c;
    while ((c = std::fgetc(f)) != EOF && c != '\n') line.push_back(char(c));
    more = c != EOF;
    if (!more && line.empty()) break;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find('\0') != std::string::npos) {
      error = location(path, line_number) + "binary data in an OBJ file";
      ok = false;
      break;
    }
    std::vector<std::string> t = tokens(line);
    if (t.empty() || t[0][0] == '#') continue;
    if (t[0] == "v") {
      glm::vec3 p;
      if (t.size() != 4 || !parse_float(t[1], p.x) || !parse_float(t[2], p.y) || !parse_float(t[3], p.z)) {
        error =
            location(path, line_number) + "expected 'v X Y Z' with three finite numbers, got '" + line + "'";
        ok = false;
      } else {
        positions.push_back(p);
      }
    } else if (t[0] == "f") {
      if (t.size() != 4) {
        error = location(path, line_number) + "expected a triangle 'f A B C', got " +
                std::to_string(t.size() - 1) + " indices";
        ok = false;
      }
      for (size_t i = 1; ok && i < 4; ++i) {
        unsigned long v = 0;
        if (!parse_index(t[i], v)) {
          error = location(path, line_number) + "bad face index '" + t[i] +
                  "' (want a plain positive 1-based index)";
          ok = false;
        } else {
          raw.push_back(v);
          raw_line.push_back(line_number);
        }
      }
    } else {
      error = location(path, line_number) + "unsupported OBJ statement '" + t[0] +
              "' (this reader takes v and f only)";
      ok = false;
    }
  }
  bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (!ok) return false;
  if (read_error) {
    error = "cannot read " + path;
    return false;
  }
  if (positions.empty() || raw.empty()) {
    error = path + ": no vertices or no faces";
    return false;
  }
  if (positions.size() > 0xffffffffu / 2) {
    error = path + ": too many vertices";
    return false;
  }
  indices.reserve(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] > positions.size()) {
      error = location(path, raw_line[i]) + "face index " + std::to_string(raw[i]) + " out of range (" +
              std::to_string(positions.size()) + " vertices)";
      indices.clear();
      return false;
    }
    indices.push_back(uint32_t(raw[i] - 1));
  }
  return true;
}

bool load_morph_clip(MorphClip& clip, const std::string& dir, std::string& error) {
  clip = MorphClip{};
  std::vector<std::vector<glm::vec3>> rotation, linear;
  std::vector<uint32_t> indices;
  if (!load_sequence(dir, "rotation", 0, rotation, indices, error)) return false;
  if (rotation.size() < 2) {
    error = "morph: need at least " + frame_path(dir, "rotation", 0) + " and " +
            frame_path(dir, "rotation", 1) + " (built by lrc-morph when lrc::offline is built)";
    return false;
  }
  if (file_exists(frame_path(dir, "linear", 0)) &&
      !load_sequence(dir, "linear", int(rotation.size()), linear, indices, error))
    return false;

  const uint32_t n = uint32_t(rotation[0].size());
  std::vector<std::vector<glm::vec3>>* copies[2] = {&rotation, &linear};
  clip.copies = linear.empty() ? 1 : 2;
  clip.copy_vertex_count = n;

  // Side by side: each copy's x range over all its in-betweens, a gap between them.
  glm::vec3 lo[2] = {glm::vec3(1e30f), glm::vec3(1e30f)}, hi[2] = {glm::vec3(-1e30f), glm::vec3(-1e30f)};
  for (int c = 0; c < clip.copies; ++c)
    for (const auto& frame : *copies[c])
      for (const glm::vec3& p : frame) {
        lo[c] = glm::min(lo[c], p);
        hi[c] = glm::max(hi[c], p);
      }
  float shift[2] = {0.0f, 0.0f};
  if (clip.copies == 2) {
    float gap = 0.25f * std::max(hi[0].y - lo[0].y, hi[0].x - lo[0].x);
    shift[0] = -0.5f * gap - hi[0].x;
    shift[1] = 0.5f * gap - lo[1].x;
  }

  for (int c = 0; c < clip.copies; ++c)
    for (uint32_t i : indices) clip.indices.push_back(i + uint32_t(c) * n);
  clip.lo = glm::vec3(1e30f);
  clip.hi = glm::vec3(-1e30f);
  std::vector<glm::vec3> normals;
  clip.frames.resize(rotation.size());
  for (size_t k = 0; k < rotation.size(); ++k) {
    std::vector<gpu::DrawVertex>& out = clip.frames[k];
    out.resize(size_t(n) * clip.copies);
    for (int c = 0; c < clip.copies; ++c) {
      const std::vector<glm::vec3>& p = (*copies[c])[k];
      compute_normals(p, indices, normals);
      for (uint32_t v = 0; v < n; ++v) {
        glm::vec3 q = p[v] + glm::vec3(shift[c], 0, 0);
        clip.lo = glm::min(clip.lo, q);
        clip.hi = glm::max(clip.hi, q);
        out[size_t(c) * n + v] = {{q.x, q.y, q.z}, {normals[v].x, normals[v].y, normals[v].z}};
      }
    }
  }
  return true;
}

void morph_clip_animate(MorphClip& clip, float seconds) {
  float phase = std::fmod(std::max(seconds, 0.0f) / clip.period, 2.0f);
  float s = phase <= 1.0f ? phase : 2.0f - phase;
  clip.t = s * s * (3.0f - 2.0f * s);
}

bool morph_clip_pose(const MorphClip& clip, gpu::DrawVertex* out, size_t capacity) {
  if (clip.frames.empty() || capacity < clip.frames[0].size()) return false;
  float f = std::clamp(clip.t, 0.0f, 1.0f) * float(clip.frames.size() - 1);
  size_t k0 = std::min(size_t(f), clip.frames.size() - 1), k1 = std::min(k0 + 1, clip.frames.size() - 1);
  float w = f - float(k0);
  const std::vector<gpu::DrawVertex>& a = clip.frames[k0];
  const std::vector<gpu::DrawVertex>& b = clip.frames[k1];
  // Adjacent in-betweens are close (a few degrees apart), so blending them is smooth.
  for (size_t v = 0; v < a.size(); ++v) {
    glm::vec3 p = glm::mix(glm::vec3(a[v].position[0], a[v].position[1], a[v].position[2]),
                           glm::vec3(b[v].position[0], b[v].position[1], b[v].position[2]), w);
    glm::vec3 n = glm::mix(glm::vec3(a[v].normal[0], a[v].normal[1], a[v].normal[2]),
                           glm::vec3(b[v].normal[0], b[v].normal[1], b[v].normal[2]), w);
    float l = glm::length(n);
    n = l > 1e-20f ? n / l : glm::vec3(a[v].normal[0], a[v].normal[1], a[v].normal[2]);
    out[v] = {{p.x, p.y, p.z}, {n.x, n.y, n.z}};
  }
  return true;
}
