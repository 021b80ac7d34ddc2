#include "lrc/offline/roi_spec.hpp"

#include "json_nesting.hpp"

#include "lrc/format.hpp"
#include "lrc/offline/rig.hpp"
#include "lrc/offline/validate.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace lrc::offline {

namespace {

using json = nlohmann::json;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

void only_keys(const json& j, const std::string& where, std::initializer_list<const char*> allowed) {
  if (!j.is_object()) fail(where, "expected an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* k) { return it.key() == k; })) {
      std::string list;
      for (const char* k : allowed) list += std::string(list.empty() ? "" : ", ") + k;
      fail(where, "unknown key \"" + it.key() + "\" (expected " + list + ")");
    }
}

Eigen::Vector3d vec3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 ||
      !std::all_of(j.begin(), j.end(), [](const json& v) { return v.is_number(); }))
    fail(where, "expected [x, y, z]");
  Eigen::Vector3d v(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!v.allFinite()) fail(where, "non-finite value");
  return v;
}

// Nesting limits. The text is scanned before parsing so that no recursive code
// (the JSON library's copy, dump and compare are recursive) ever sees a deep document;
// select() recurses once per nested "rings" and is bounded separately.
constexpr size_t kMaxJsonDepth = 64;
constexpr int kMaxSelectionDepth = 16;

void check_nesting(const std::string& text, const std::string& source) {
  const size_t at = detail::json_nesting_overflow(text, kMaxJsonDepth);
  if (at != std::string_view::npos) fail(source, detail::json_nesting_message(kMaxJsonDepth, at));
}

// {"joint": "NAME", "min_weight": w}: the vertices weighted at least w on the joint
// (docs/skins.md; min_weight defaults to the rig's default core weight).
std::vector<uint32_t> select_joint(const json& j, const std::string& where, const Topology& topo,
                                   const Rig* rig) {
  only_keys(j, where, {"joint", "min_weight"});
  if (!j["joint"].is_string()) fail(where + ".joint", "expected a joint name string");
  const std::string joint = j["joint"].get<std::string>();
  double min_weight = SkinRigOptions{}.core_weight;
  if (j.contains("min_weight")) {
    if (!j["min_weight"].is_number()) fail(where + ".min_weight", "expected a number in (0, 1]");
    min_weight = j["min_weight"].get<double>();
    if (!(min_weight > 0 && min_weight <= 1)) fail(where + ".min_weight", "must be in (0, 1]");
  }
  if (!rig || rig->empty())
    fail(where, "joint \"" + joint + "\": the mesh has no skin (joint selections need a skinned glTF mesh)");
  std::vector<uint32_t> out = select_by_joint(*rig, topo, joint, min_weight, where);
  if (out.empty())
    fail(where, "joint \"" + joint + "\" has no vertex weighted >= " + std::to_string(min_weight));
  return out;
}

std::vector<uint32_t> select(const json& j, const std::string& where, const Mesh& mesh, const Topology& topo,
                             const Rig* rig, int depth = 0) {
  if (depth > kMaxSelectionDepth)
    fail(where,
         "selections nested deeper than " + std::to_string(kMaxSelectionDepth) + " levels of \"rings\"");
  if (j.is_object() && j.contains("joint")) return select_joint(j, where, topo, rig);
  only_keys(j, where, {"indices", "sphere", "rings", "all"});
  if (j.size() != 1) fail(where, "a selection has exactly one of indices, sphere, rings, all, joint");
  const size_t n = mesh.positions.size();
  std::vector<uint32_t> out;
  if (j.contains("indices")) {
    const json& list = j["indices"];
    if (!list.is_array()) fail(where + ".indices", "expected an array of vertex indices");
    for (size_t k = 0; k < list.size(); ++k) {
      if (!list[k].is_number_integer()) fail(where + ".indices[" + std::to_string(k) + "]", "not an integer");
      const long long v = list[k].get<long long>();
      if (v < 0 || size_t(v) >= n)
        fail(where + ".indices[" + std::to_string(k) + "]",
             "vertex " + std::to_string(v) + " out of range (mesh has " + std::to_string(n) + ")");
      if (!topo.referenced(size_t(v)))
        fail(where + ".indices[" + std::to_string(k) + "]",
             "vertex " + std::to_string(v) + " is not used by any face");
      out.push_back(uint32_t(v));
    }
  } else if (j.contains("sphere")) {
    const json& s = j["sphere"];
    only_keys(s, where + ".sphere", {"center", "radius"});
    if (!s.contains("center") || !s.contains("radius") || !s["radius"].is_number())
      fail(where + ".sphere", "needs \"center\": [x, y, z] and \"radius\": r");
    const Eigen::Vector3d c = vec3(s["center"], where + ".sphere.center");
    const double r = s["radius"].get<double>();
    if (!(r > 0)) fail(where + ".sphere.radius", "must be positive");
    for (size_t i = 0; i < n; ++i)
      if (topo.referenced(i) && (mesh.positions[i] - c).norm() <= r) out.push_back(uint32_t(i));
  } else if (j.contains("rings")) {
    const json& r = j["rings"];
    only_keys(r, where + ".rings", {"around", "count"});
    if (!r.contains("around") || !r.contains("count") || !r["count"].is_number_integer() ||
        r["count"].get<long long>() < 0)
      fail(where + ".rings", "needs \"around\": SELECTION and \"count\": k >= 0");
    std::vector<uint8_t> in(n, 0);
    std::vector<uint32_t> front = select(r["around"], where + ".rings.around", mesh, topo, rig, depth + 1);
    for (uint32_t v : front) in[v] = 1;
    // Each ring adds at least one new vertex or the front is empty: at most n rings do work.
    const long long count = r["count"].get<long long>();
    for (long long ring = 0; ring < count && !front.empty(); ++ring) {
      std::vector<uint32_t> next;
      for (uint32_t v : front)
        for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e)
          if (!in[topo.ring[e]]) in[topo.ring[e]] = 1, next.push_back(topo.ring[e]);
      front.swap(next);
    }
    for (size_t i = 0; i < n; ++i)
      if (in[i]) out.push_back(uint32_t(i));
  } else {
    if (j["all"] != true) fail(where + ".all", "must be true");
    for (size_t i = 0; i < n; ++i)
      if (topo.referenced(i)) out.push_back(uint32_t(i));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.empty()) fail(where, "selects no vertex");
  return out;
}

std::string name_of(const json& j, const std::string& where) {
  if (!j.contains("name") || !j["name"].is_string()) fail(where, "needs a \"name\" string");
  const std::string name = j["name"].get<std::string>();
  // The asset stores names NUL-terminated in format::kNameCapacity bytes: a NUL inside
  // would cut the name short ("a\u0000x" and "a\u0000y" would both load as "a").
  if (name.find('\0') != std::string::npos)
    fail(where + ".name", "contains a NUL character (\\u0000) at byte " + std::to_string(name.find('\0')));
  if (name.empty() || name.size() >= format::kNameCapacity || name.find('/') != std::string::npos)
    fail(where + ".name",
         "\"" + name + "\" must be 1 to " + std::to_string(format::kNameCapacity - 1) + " bytes without '/'");
  return name;
}

}  // namespace

std::vector<RoiSpec> parse_roi_spec(const std::string& text, const Mesh& mesh, const Topology& topo,
                                    const std::string& source, const Rig* rig, SpecHandles handles) {
  check_nesting(text, source);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers that overflow
    fail(source, std::string("invalid JSON: ") + e.what());
  }
  only_keys(doc, source, {"rois"});
  if (!doc.contains("rois") || !doc["rois"].is_array() || doc["rois"].empty())
    fail(source, "needs a non-empty \"rois\" array");
  std::vector<RoiSpec> rois;
  std::set<std::string> roi_names;
  for (size_t r = 0; r < doc["rois"].size(); ++r) {
    const json& jr = doc["rois"][r];
    const std::string where = source + ": rois[" + std::to_string(r) + "]";
    only_keys(jr, where, {"name", "region", "handles"});
    RoiSpec roi;
    roi.name = name_of(jr, where);
    if (!roi_names.insert(roi.name).second) fail(where + ".name", "duplicate ROI name \"" + roi.name + "\"");
    if (!jr.contains("region")) fail(where, "needs a \"region\" selection");
    roi.region = select(jr["region"], where + ".region", mesh, topo, rig);
    const bool listed = jr.contains("handles");
    if (handles == SpecHandles::optional ? listed && !jr["handles"].is_array()
                                         : !listed || !jr["handles"].is_array() || jr["handles"].empty())
      fail(where, handles == SpecHandles::optional ? "\"handles\" must be an array"
                                                   : "needs a non-empty \"handles\" array");
    std::set<std::string> handle_names;
    for (size_t h = 0; listed && h < jr["handles"].size(); ++h) {
      const json& jh = jr["handles"][h];
      const std::string hw = where + ".handles[" + std::to_string(h) + "]";
      only_keys(jh, hw, {"name", "select", "pivot"});
      HandleSpec handle;
      handle.name = name_of(jh, hw);
      if (!handle_names.insert(handle.name).second)
        fail(hw + ".name", "duplicate handle name \"" + handle.name + "\"");
      if (!jh.contains("select")) fail(hw, "needs a \"select\" selection");
      handle.vertices = select(jh["select"], hw + ".select", mesh, topo, rig);
      if (jh.contains("pivot")) {
        handle.pivot = vec3(jh["pivot"], hw + ".pivot");
        if (handle.pivot->cwiseAbs().maxCoeff() > kMaxCoordinate)
          fail(hw + ".pivot", coordinate_limit_message(handle.pivot->cwiseAbs().maxCoeff()));
      }
      roi.handles.push_back(std::move(handle));
    }
    rois.push_back(std::move(roi));
  }
  // Overlapping ROIs would solve one vertex twice: not supported.
  std::vector<int> owner(mesh.positions.size(), -1);
  for (size_t r = 0; r < rois.size(); ++r)
    for (uint32_t v : rois[r].region) {
      if (owner[v] >= 0)
        fail(source, "ROIs \"" + rois[owner[v]].name + "\" and \"" + rois[r].name + "\" overlap (vertex " +
                         std::to_string(v) + " is in both); overlapping ROIs are not supported");
      owner[v] = int(r);
    }
  return rois;
}

std::vector<RoiSpec> read_roi_spec_file(const std::string& path, const Mesh& mesh, const Topology& topo,
                                        const Rig* rig, SpecHandles handles) {
  return parse_roi_spec(read_text(path), mesh, topo, path, rig, handles);
}

RoiSpec parse_sel(const std::string& text, const Mesh& mesh, const std::string& source) {
  RoiSpec roi;
  roi.name = "roi";
  HandleSpec handle;
  handle.name = "handle";
  handle.pivot = Eigen::Vector3d::Zero();
  std::istringstream in(text);
  std::string line;
  size_t vertex = 0, line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string word;
    while (words >> word) {
      if (word != "0" && word != "1" && word != "2")
        fail(source + ":" + std::to_string(line_number),
             "label \"" + word + "\" is not 0 (fixed), 1 (region) or 2 (handle)");
      if (vertex >= mesh.positions.size())
        fail(source + ":" + std::to_string(line_number),
             "more labels than the mesh's " + std::to_string(mesh.positions.size()) + " vertices");
      if (word != "0") roi.region.push_back(uint32_t(vertex));
      if (word == "2") handle.vertices.push_back(uint32_t(vertex));
      ++vertex;
    }
  }
  if (vertex != mesh.positions.size())
    fail(source, std::to_string(vertex) + " labels for a mesh of " + std::to_string(mesh.positions.size()) +
                     " vertices");
  if (roi.region.empty()) fail(source, "no vertex is labelled 1 or 2 (empty region)");
  if (handle.vertices.empty()) fail(source, "no vertex is labelled 2 (empty handle)");
  roi.handles.push_back(std::move(handle));
  return roi;
}

RoiSpec read_sel_file(const std::string& path, const Mesh& mesh) {
  return parse_sel(read_text(path), mesh, path);
}

RoiRoles classify_roi(const RoiSpec& roi, const Mesh& mesh, const Topology& topo) {
  const size_t n = mesh.positions.size();
  const std::string where = "ROI \"" + roi.name + "\"";
  RoiRoles out;
  out.role.assign(n, RoiRoles::outside);
  out.handle_of.assign(n, -1);
  for (uint32_t v : roi.region) {
    if (v >= n || !topo.referenced(v))
      fail(where, "region vertex " + std::to_string(v) + " is not on the mesh");
    out.role[v] = RoiRoles::free;
  }
  for (size_t h = 0; h < roi.handles.size(); ++h) {
    const HandleSpec& hs = roi.handles[h];
    if (hs.vertices.empty()) fail(where, "handle \"" + hs.name + "\" selects no vertex");
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (uint32_t v : hs.vertices) {
      if (v >= n || out.role[v] == RoiRoles::outside)
        fail(where, "handle \"" + hs.name + "\" vertex " + std::to_string(v) + " lies outside the region");
      if (out.handle_of[v] >= 0)
        fail(where, "vertex " + std::to_string(v) + " is in handles \"" + roi.handles[out.handle_of[v]].name +
                        "\" and \"" + hs.name + "\"");
      out.handle_of[v] = int32_t(h);
      centroid += mesh.positions[v];
    }
    out.pivots.push_back(hs.pivot ? *hs.pivot : Eigen::Vector3d(centroid / double(hs.vertices.size())));
  }
  size_t fixed_handles = 0;
  for (uint32_t v : roi.region) {
    bool boundary = false;
    for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e)
      boundary |= out.role[topo.ring[e]] == RoiRoles::outside;
    if (out.handle_of[v] >= 0) {
      out.role[v] = RoiRoles::handle;
      ++out.handle_vertex_count;
      fixed_handles += boundary;
    } else if (boundary) {
      out.role[v] = RoiRoles::fixed;
      ++out.fixed_count;
    } else {
      ++out.free_count;
    }
  }
  if (fixed_handles)
    out.warnings.push_back(where + ": " + std::to_string(fixed_handles) +
                           " handle vertices lie on the region's fixed boundary; they follow the handle");
  if (out.free_count == 0) fail(where, "has no free vertex (every region vertex is fixed or a handle)");

  // Every free component needs a constrained neighbour, else both systems are singular.
  std::vector<uint8_t> seen(n, 0);
  for (uint32_t start : roi.region) {
    if (out.role[start] != RoiRoles::free || seen[start]) continue;
    bool anchored = false;
    std::vector<uint32_t> stack = {start};
    seen[start] = 1;
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e) {
        const uint32_t w = topo.ring[e];
        if (out.role[w] == RoiRoles::free) {
          if (!seen[w]) seen[w] = 1, stack.push_back(w);
        } else {
          anchored = true;
        }
      }
    }
    if (!anchored)
      fail(where,
           "the free vertices connected to vertex " + std::to_string(start) +
               " touch no fixed or handle vertex (singular system): add a handle there or shrink the region");
  }
  return out;
}

}  // namespace lrc::offline
