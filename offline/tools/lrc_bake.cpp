// lrc-bake: mesh + ROI spec -> .lrc asset; --inspect: the asset-pipeline lint.
#include "atomic_file.hpp"
#include "lrc/format.hpp"
#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/inspect.hpp"
#include "lrc/offline/repair.hpp"
#include "lrc/offline/rig.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/topology.hpp"
#include "lrc/offline/validate.hpp"
#include "tool_cli.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

namespace {

const char* kUsage =
    "usage: lrc-bake MESH (--spec SPEC.json | --sel FILE.sel | --rig skin [--spec SPEC.json] [--core-weight "
    "W] [--peak-margin M]\n"
    "                [--peaks unreached|all] [--twist on|off]) -o ASSET.lrc\n"
    "                [--precision float|double] [--weights uniform|cotangent] [--mesh NAME|INDEX] [-MD "
    "DEPFILE] [--quiet]\n"
    "                [--repair]\n"
    "       lrc-bake --inspect MESH|ASSET.lrc [--json] [--mesh NAME|INDEX] [--repair]\n"
    "       lrc-bake --help | --version\n"
    "SPEC.json or FILE.sel '-': read from stdin (for scripts).\n"
    "MESH: .obj .off .ply .gltf .glb. See docs/roi-spec.md for the spec and docs/format.md for the asset.\n"
    "--mesh NAME|INDEX: which glTF mesh to bake, alone (default: mesh 0, and where it is skinned every mesh\n"
    "  bound to its skin, as one character; --inspect lists them).\n"
    "-MD DEPFILE: also write DEPFILE, \"ASSET.lrc: \" and every file the bake read (the mesh, a .gltf's "
    "buffers,\n"
    "  the spec or selection) in Makefile syntax, for add_custom_command(DEPFILE), Ninja's depfile, Make.\n"
    "  The asset records those files' digests and one over them and the settings (its INPT section).\n"
    "--repair: repair the mesh's topology first (docs/morph.md \"Repair\"): weld vertices at exactly the "
    "same\n"
    "  position (and skin), drop faces naming a vertex twice, zero-area and duplicated faces, orient faces\n"
    "  consistently, split non-manifold vertices and edges into their fans (new vertices appended, with the\n"
    "  old one's skin weights); one line per kind of fix to stderr. --inspect --repair: inspects the\n"
    "  repaired mesh.\n"
    "--inspect ASSET.lrc: the asset's counts and what it was baked from (inputs, sizes, digests).\n"
    "--resource-root DIR: a .gltf's buffer files may lie anywhere inside DIR (default: only inside the\n"
    "  .gltf's own folder); absolute paths, '..' and links leading out, and non-regular files are refused.\n"
    "--weights cotangent|uniform: the Laplacian's edge weights (default cotangent: (cot a + cot b) / 2,\n"
    "  clamped to [1e-3, 1e3] x the mean; the asset gains the EWGT and CFAN sections, docs/format.md). It\n"
    "  refines to lower distortion on every mesh measured (docs/benchmarks.md) and is far better on\n"
    "  irregular (low-poly) meshes; uniform: the paper's weights, ~1% less one-shot distortion on regular "
    "ones.\n"
    "--rig skin: handles from a skinned glTF mesh (docs/skins.md): one per weighted joint, named by the "
    "joint:\n"
    "  its core (vertices weighted >= W on it, --core-weight, default 0.9) when that has at least 3 "
    "vertices,\n"
    "  else its peak (where it is the strongest joint, within M of its largest weight, --peak-margin, "
    "default\n"
    "  0.1; negative: no peaks); the bake prints what drives each joint's vertices; one ROI\n"
    "  \"skin\" over the mesh, or with --spec the spec's ROIs (whose \"handles\" may then be left out), "
    "each\n"
    "  given the joints' cores inside its region after its own handles.\n"
    "--twist on|off: with --rig skin, bake the twist fields (default on; docs/skins.md): per vertex how\n"
    "  much of each joint's twist about its bone it takes after the solve; off: no TWST section.\n";

// One Makefile-syntax dependency line, as compilers' -MD writes it: spaces, '#' and
// backslashes escaped with a backslash, '$' doubled.
std::string depfile_text(const std::string& target, const std::vector<std::string>& deps) {
  const auto escape = [](const std::string& path) {
    std::string out;
    for (char c : path) {
      if (c == ' ' || c == '#' || c == '\\') out += '\\';
      if (c == '$') out += '$';
      out += c;
    }
    return out;
  };
  std::string text = escape(target) + ":";
  for (const std::string& d : deps) text += " \\\n  " + escape(d);
  return text + "\n";
}

// The settings the bake's result depends on, spelled out; the asset keeps its FNV-1a 64.
std::string settings_text(const lrc::offline::BakeOptions& o, const std::string& rig_mode,
                          const lrc::offline::SkinRigOptions& rig, const lrc::offline::ImportOptions& import,
                          const std::string& spec_path, const std::string& sel_path) {
  const std::string twist = o.twist_fields ? " twist=on" : " twist=off";
  char core[96];
  std::snprintf(core, sizeof core, "%.17g peak-margin=%.17g peaks=%s", rig.core_weight, rig.peak_margin,
                rig.peaks == lrc::offline::SkinRigOptions::Peaks::all ? "all" : "unreached");
  return std::string("lrc-bake ") + lrc::version_string() + " format " + std::to_string(lrc::kFormatVersion) +
         "; precision=" + (o.precision == lrc::offline::Precision::double_precision ? "double" : "float") +
         "; weights=" + (o.weights == lrc::offline::LaplacianWeights::cotangent ? "cotangent" : "uniform") +
         "; ordering=" + (o.ordering == lrc::offline::Ordering::amd ? "amd" : "nd") +
         "; group-columns=" + (o.group_columns ? "1" : "0") +
         "; rig=" + (rig_mode.empty() ? std::string("none") : rig_mode + " core-weight=" + core + twist) +
         "; rois=" + (sel_path.empty() ? (spec_path.empty() ? "rig" : "spec") : "sel") + "; mesh=" +
         (!import.gltf_mesh_name.empty() ? "name:" + import.gltf_mesh_name
                                         : std::to_string(import.gltf_mesh));
}

// What --inspect ASSET.lrc says of its twist fields: nothing when it has none.
std::string twist_text(const std::string& path, const lrc::Asset* asset, bool json) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const lrc::offline::TwistSummary twist = lrc::offline::asset_twist_summary(bytes);
  if (!twist.present) return "";
  std::vector<std::string> names(lrc::asset_joint_count(asset));
  for (uint32_t j = 0; j < names.size(); ++j) {
    lrc::JointInfo info;
    if (lrc::asset_joint_info(asset, j, &info) == lrc::Status::ok) names[j] = info.name;
  }
  if (!json) return lrc::offline::twist_summary_text(twist, names);
  std::string out = ", \"twist\": {\"split_joints\": [";
  size_t split = 0;
  for (size_t j = 0; j < twist.child.size(); ++j)
    if (twist.child[j] != lrc::format::kNoJoint)
      out += std::string(split++ ? ", " : "") + "{\"joint\": " + lrc::tools::json_quoted(names[j]) +
             ", \"child\": " + lrc::tools::json_quoted(names[twist.child[j]]) + "}";
  return out + "], \"entries\": " + std::to_string(twist.entries) +
         ", \"blended_vertices\": " + std::to_string(twist.blended_vertices) + "}";
}

// lrc-bake --inspect ASSET.lrc: the asset's counts and its INPT records.
int inspect_asset(const std::string& path, bool json) {
  lrc::Asset* asset = nullptr;
  const lrc::Status st = lrc::load_asset_file(path.c_str(), &asset);
  if (st != lrc::Status::ok) {
    std::cerr << "lrc-bake: " << path << ": " << lrc::status_message(st) << "\n";
    return 1;
  }
  const auto hex = [](uint64_t v) {
    char text[24];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
    return std::string(text);
  };
  static const char* const kRoles[] = {"?", "mesh", "buffer", "spec", "selection"};
  uint64_t digest = 0, settings = 0;
  const bool has_inputs = lrc::asset_input_digest(asset, &digest, &settings);
  const std::string counts[][2] = {{"vertices", std::to_string(lrc::asset_vertex_count(asset))},
                                   {"render vertices", std::to_string(lrc::asset_render_vertex_count(asset))},
                                   {"faces", std::to_string(lrc::asset_face_count(asset))},
                                   {"ROIs", std::to_string(lrc::asset_roi_count(asset))},
                                   {"handles", std::to_string(lrc::asset_handle_count(asset))},
                                   {"joints", std::to_string(lrc::asset_joint_count(asset))}};
  std::string out;
  if (json) {
    out = "{\"asset\": " + lrc::tools::json_quoted(path) +
          ", \"format\": " + std::to_string(lrc::kFormatVersion);
    for (const auto& c : counts) {
      std::string key = c[0];  // "render vertices" -> "render_vertices"
      for (char& ch : key) ch = ch == ' ' ? '_' : char(std::tolower(static_cast<unsigned char>(ch)));
      out += ", " + lrc::tools::json_quoted(key) + ": " + c[1];
    }
    if (has_inputs)
      out += ", \"input_digest\": \"" + hex(digest) + "\", \"settings_digest\": \"" + hex(settings) + "\"";
    out += ", \"inputs\": [";
  } else {
    out = path + ": lrc asset (format " + std::to_string(lrc::kFormatVersion) + ")";
    for (const auto& c : counts) out += ", " + c[1] + " " + c[0];
    out += has_inputs ? "\ninput digest " + hex(digest) + " (settings digest " + hex(settings) + ")\n"
                      : "\nno input record (baked in memory, not by lrc-bake)\n";
  }
  for (uint32_t k = 0; k < lrc::asset_input_count(asset); ++k) {
    lrc::InputInfo in;
    lrc::asset_input_info(asset, k, &in);
    if (json)
      out += std::string(k ? ", " : "") + "{\"role\": \"" + kRoles[in.role] +
             "\", \"name\": " + lrc::tools::json_quoted(in.name) + ", \"size\": " + std::to_string(in.size) +
             ", \"digest\": \"" + hex(in.digest) + "\"}";
    else
      out += std::string("  ") + kRoles[in.role] + " " + in.name + ": " + std::to_string(in.size) +
             " bytes, digest " + hex(in.digest) + "\n";
  }
  if (json) out += "]";
  out += twist_text(path, asset, json);
  if (json) out += "}\n";
  std::cout << out;
  lrc::destroy_asset(asset);
  return 0;
}

// Whether --repair would make the mesh bakeable (for the hint after a refusal).
bool repair_would_fix(const lrc::offline::ImportedMesh& imported) {
  try {
    return lrc::offline::plan_repair(imported.mesh, lrc::offline::bake_repair_options(imported))
        .remaining.empty();
  } catch (const lrc::offline::Error&) {
    return false;  // e.g. an out-of-range index: nothing to plan
  }
}

// --repair: one plan from the imported mesh, applied to the whole import (render
// vertices, attributes, skin); what it did goes to stderr.
lrc::offline::ImportedMesh repaired(const lrc::offline::ImportedMesh& imported) {
  using namespace lrc::offline;
  const MeshRepair plan = plan_repair(imported.mesh, bake_repair_options(imported));
  for (const auto& line : plan.actions) std::cerr << "lrc-bake: repair: " << line << "\n";
  for (const auto& line : plan.notes) std::cerr << "lrc-bake: repair: note: " << line << "\n";
  std::fprintf(stderr, "lrc-bake: repair: %s%zu -> %zu vertices, %zu -> %zu faces\n",
               plan.changed() ? "" : "nothing to repair; ", imported.mesh.positions.size(),
               plan.source_vertex.size(), imported.mesh.faces.size(), plan.faces.size());
  return apply_repair(plan, imported);
}

int usage_error(const std::string& message) {
  std::cerr << "lrc-bake: " << message << "\n" << kUsage;
  return 2;
}

// -o must not name an input: compared by device and inode, so "./m.obj" or a link to it match too.
void refuse_output_over_inputs(const std::string& out_path,
                               std::initializer_list<const std::string*> inputs) {
  for (const std::string* in : inputs)
    if (!in->empty() && lrc::tools::same_file(*in, out_path))
      throw lrc::offline::Error("-o " + out_path + " is the input " + *in + ": refusing to overwrite it");
}

// The final proof that the runtime accepts the asset: the written temporary is loaded
// with lrc::load_asset_file before it is renamed into place; a refusal keeps the old file.
void write_verified_asset(const std::string& out_path, const std::vector<uint8_t>& bytes) {
  const std::string problem =
      lrc::tools::write_file_atomically(out_path, bytes.data(), bytes.size(), [](const std::string& temp) {
        lrc::Asset* asset = nullptr;
        const lrc::Status status = lrc::load_asset_file(temp.c_str(), &asset);
        lrc::destroy_asset(asset);
        return status == lrc::Status::ok
                   ? std::string()
                   : std::string("the runtime refuses the baked asset (") + lrc::status_message(status) + ")";
      });
  if (!problem.empty()) throw lrc::offline::Error(problem);
}

}  // namespace

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  using namespace lrc::offline;
  std::string mesh_path, spec_path, sel_path, out_path, rig_mode, depfile_path;
  SkinRigOptions rig_options;
  bool inspect = false, json = false, quiet = false, repair = false, twist = true, twist_given = false;
  BakeOptions options;
  options.weights =
      LaplacianWeights::cotangent;  // the tool's default: the best measured (docs/benchmarks.md)
  ImportOptions import_options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--spec")
        spec_path = value("--spec");
      else if (a == "--sel")
        sel_path = value("--sel");
      else if (a == "-o" || a == "--output")
        out_path = value("-o");
      else if (a == "--rig") {
        rig_mode = value("--rig");
        if (rig_mode != "skin") return usage_error("--rig must be skin, not \"" + rig_mode + "\"");
      } else if (a == "--core-weight") {
        const std::string w = value("--core-weight");
        char* end = nullptr;
        rig_options.core_weight = std::strtod(w.c_str(), &end);
        if (w.empty() || *end != '\0' || !(rig_options.core_weight > 0 && rig_options.core_weight <= 1))
          return usage_error("--core-weight must be a number in (0, 1], not \"" + w + "\"");
      } else if (a == "--peak-margin") {
        const std::string m = value("--peak-margin");
        char* end = nullptr;
        rig_options.peak_margin = std::strtod(m.c_str(), &end);
        if (m.empty() || *end != '\0' || !(rig_options.peak_margin < 1))
          return usage_error("--peak-margin must be a number below 1 (negative: no peaks), not \"" + m +
                             "\"");
      } else if (a == "--peaks") {
        const std::string p = value("--peaks");
        if (p == "unreached")
          rig_options.peaks = SkinRigOptions::Peaks::unreached;
        else if (p == "all")
          rig_options.peaks = SkinRigOptions::Peaks::all;
        else
          return usage_error("--peaks must be unreached or all, not \"" + p + "\"");
      } else if (a == "--twist") {
        const std::string t = value("--twist");
        if (t != "on" && t != "off") return usage_error("--twist must be on or off, not \"" + t + "\"");
        twist = t == "on", twist_given = true;
      } else if (a == "-MD")
        depfile_path = value("-MD");
      else if (a == "--inspect")
        inspect = true;
      else if (a == "--json")
        json = true;
      else if (a == "--quiet")
        quiet = true;
      else if (a == "--repair")
        repair = true;
      else if (a == "--resource-root")
        import_options.resource_root = value("--resource-root");
      else if (a == "--mesh")
        set_gltf_mesh(import_options, value("--mesh"));
      else if (a == "--precision") {
        const std::string p = value("--precision");
        if (p == "float")
          options.precision = Precision::single;
        else if (p == "double")
          options.precision = Precision::double_precision;
        else
          return usage_error("--precision must be float or double, not \"" + p + "\"");
      } else if (a == "--weights") {
        const std::string w = value("--weights");
        if (w == "uniform")
          options.weights = LaplacianWeights::uniform;
        else if (w == "cotangent")
          options.weights = LaplacianWeights::cotangent;
        else
          return usage_error("--weights must be uniform or cotangent, not \"" + w + "\"");
      } else if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--version") {
        std::cout << lrc::tools::version_line("lrc-bake");
        return 0;
      } else if (!a.empty() && a[0] == '-')
        return usage_error("unknown option " + a);
      else if (mesh_path.empty())
        mesh_path = a;
      else
        return usage_error("unexpected argument " + a);
    } catch (const std::invalid_argument& e) {
      return usage_error(e.what());
    }
  }
  if (mesh_path.empty()) return usage_error("no mesh given");

  try {
    if (inspect && lrc::tools::lower_extension(mesh_path) == "lrc") return inspect_asset(mesh_path, json);
    ImportedMesh imported = import_mesh_file(mesh_path, import_options);
    if (repair) imported = repaired(imported);
    if (inspect) {
      const Inspection in =
          inspect_mesh(imported, rig_options);  // with the importer's warnings, as the bake prints them
      std::cout << (json ? inspection_json(in, mesh_path) : inspection_text(in, mesh_path));
      return in.bakeable() ? 0 : 1;
    }
    if (out_path.empty()) return usage_error("no output given (-o ASSET.lrc)");
    if (int(!spec_path.empty() || !rig_mode.empty()) + int(!sel_path.empty()) != 1)
      return usage_error(
          "give exactly one of --spec, --sel or --rig skin (--rig skin may take a --spec for its ROI "
          "layout)");
    if (twist_given && rig_mode.empty()) return usage_error("--twist applies to --rig skin bakes only");
    options.twist_fields = twist && !rig_mode.empty();
    // '-' is stdin, read whole here, before any work; it names no file -o could overwrite.
    std::string stdin_text;
    if (spec_path == "-" || sel_path == "-")
      stdin_text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    const std::string no_file;
    refuse_output_over_inputs(out_path, {&mesh_path, spec_path == "-" ? &no_file : &spec_path,
                                         sel_path == "-" ? &no_file : &sel_path});
    if (!depfile_path.empty())
      refuse_output_over_inputs(depfile_path, {&mesh_path, spec_path == "-" ? &no_file : &spec_path,
                                               sel_path == "-" ? &no_file : &sel_path, &out_path});
    const auto t0 = std::chrono::steady_clock::now();
    const MeshReport report = validate_mesh(imported.mesh);
    if (!report.ok()) {
      std::cerr << "lrc-bake: " << mesh_path << " cannot be baked:\n";
      for (const auto& p : report.problems) std::cerr << "  " << p << "\n";
      if (!repair && repair_would_fix(imported))
        std::cerr
            << "lrc-bake: --repair fixes this (it welds exact duplicate vertices, drops repeated-vertex, "
               "zero-area and duplicated faces, re-orients faces and splits non-manifold vertices)\n";
      return 1;
    }
    for (const auto& w : imported.warnings) std::cerr << "lrc-bake: warning: " << w << "\n";
    for (const auto& w : report.warnings) std::cerr << "lrc-bake: warning: " << w << "\n";
    if (!quiet && imported.mesh.positions.size() > 50000)
      std::cerr << "lrc-bake: " << mesh_path << ": building topology...\n";
    if (!quiet)  // progress to stderr, only once the bake has taken more than 2 s
      options.progress = [t0](const BakeProgress& p) {
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (seconds < 2.0) return;
        if (p.roi_name)
          std::fprintf(stderr, "lrc-bake: %3.0f%% ROI %zu/%zu \"%s\": %s... (%.1f s)\n", 100 * p.fraction,
                       p.roi + 1, p.roi_count, p.roi_name->c_str(), p.stage, seconds);
        else
          std::fprintf(stderr, "lrc-bake: %3.0f%% %s... (%.1f s)\n", 100 * p.fraction, p.stage, seconds);
      };
    const Topology topo = build_topology(imported.mesh);
    // The spec or selection, read once: the text parsed is the text the asset's INPT
    // digests ('-': stdin, read above).
    const std::string& rois_path = sel_path.empty() ? spec_path : sel_path;
    const std::string rois_name = rois_path == "-" ? "<stdin>" : rois_path;
    std::string rois_text = stdin_text;
    if (!rois_path.empty() && rois_path != "-") {
      std::ifstream in(rois_path, std::ios::binary);
      if (!in) throw Error(rois_path + ": cannot open");
      rois_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    std::vector<RoiSpec> rois;
    if (!sel_path.empty())
      rois = {parse_sel(rois_text, imported.mesh, rois_name)};
    else if (rig_mode.empty())
      rois = parse_roi_spec(rois_text, imported.mesh, topo, rois_name, &imported.rig);
    else {
      if (imported.rig.empty())
        throw Error(mesh_path + ": --rig skin: the mesh has no skin (a skinned glTF mesh is needed)");
      SkinRigReport rig_report;
      if (spec_path.empty())
        rois = {rig_from_skin(imported.mesh, topo, imported.rig, rig_options, &rig_report)};
      else {  // the spec lays out the ROIs; the joints' cores give their handles
        std::vector<RoiSpec> layout =
            parse_roi_spec(rois_text, imported.mesh, topo, rois_name, &imported.rig, SpecHandles::optional);
        rois = rig_rois_from_skin(imported.mesh, topo, imported.rig, std::move(layout), rig_options,
                                  &rig_report);
      }
      for (const auto& w : rig_report.warnings)
        std::cerr << "lrc-bake: warning: " << mesh_path << ": --rig skin: " << w << "\n";
      if (!quiet)
        std::printf(
            "rig from skin: %zu joints, %zu handles (core weight %g; %zu peaks, margin %g), %zu handle "
            "vertices, %zu free\n%s",
            rig_report.joints, rig_report.handles, rig_options.core_weight, rig_report.peak_handles,
            rig_options.peak_margin, rig_report.handle_vertices, rig_report.free_vertices,
            joint_rig_lines(rig_report).c_str());
    }
    options.rig = &imported.rig;  // a skinned mesh keeps its skeleton in the asset
    // What the bake read, for the asset's INPT and the depfile: the importer's files,
    // then the spec or selection (stdin by its bytes, under the name "<stdin>").
    std::vector<InputFile> inputs = imported.inputs;
    if (!rois_path.empty()) {
      const auto role = sel_path.empty() ? lrc::format::InputRole::spec : lrc::format::InputRole::selection;
      inputs.push_back({rois_name, uint32_t(role), rois_text.size(),
                        lrc::format::fnv1a64(rois_text.data(), rois_text.size())});
    }
    const std::string settings =
        settings_text(options, rig_mode, rig_options, import_options, spec_path, sel_path);
    options.inputs = &inputs;
    options.settings_digest = lrc::format::fnv1a64(settings.data(), settings.size());
    const BakeResult result =
        bake_asset(imported.mesh, imported.render, imported.attributes, topo, rois, options);
    for (const auto& w : result.warnings) std::cerr << "lrc-bake: warning: " << w << "\n";
    write_verified_asset(out_path, result.bytes);
    if (!depfile_path.empty()) {  // after the asset: a build system that sees the depfile sees the asset too
      std::vector<std::string> deps;
      for (const InputFile& in : inputs)
        if (in.path != "<stdin>") deps.push_back(in.path);
      const std::string text = depfile_text(out_path, deps);
      const std::string problem = lrc::tools::write_file_atomically(depfile_path, text.data(), text.size());
      if (!problem.empty()) throw Error(problem);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!quiet) {
      for (const auto& r : result.rois)
        std::printf(
            "ROI %-16s %7zu vertices %7zu free %6zu fixed %6zu handle (%zu handles) %9zu factor nonzeros "
            "%10zu bytes (%.0f B/vertex)\n",
            r.name.c_str(), r.vertices, r.free, r.fixed, r.handle_vertices, r.handles, r.factor_nonzeros,
            r.bytes, double(r.bytes) / double(r.vertices));
      std::printf("wrote %s: %zu bytes, %zu vertices, %zu faces, %zu ROIs, %s weights, baked in %.3f s\n",
                  out_path.c_str(), result.bytes.size(), imported.mesh.positions.size(),
                  imported.mesh.faces.size(), result.rois.size(),
                  options.weights == LaplacianWeights::cotangent ? "cotangent" : "uniform", seconds);
      if (result.twist.present) {
        std::vector<std::string> names;
        for (const Joint& j : imported.rig.skeleton.joints) names.push_back(j.name);
        std::printf("%s", twist_summary_text(result.twist, names).c_str());
      }
    }
    return 0;
  } catch (const Error& e) {
    std::cerr << "lrc-bake: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "lrc-bake: unexpected failure: " << e.what() << "\n";
    return 1;
  }
}
