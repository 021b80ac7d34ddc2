// lrc_regenerate_golden: rewrites tests/data/golden-bar-v1.lrc and its pinned pose
// from the current baker and runtime. Run it only when the format changed on purpose
// (after bumping lrc::format::kVersion) or the baker's output did within the format
// (e.g. another vertex order), and review the diff; the golden test never
// writes these files, so regenerating cannot make a test pass by itself.
#include "lrc/offline/bake.hpp"
#include "offline_files.hpp"
#include "support/golden_bar.hpp"

#include <cstdio>
#include <string>

int main() {
  using namespace lrc::test;
  const std::vector<uint8_t> bytes = golden::bake_bar();
  lrc::Asset* asset = nullptr;
  if (const lrc::Status s = lrc::load_asset(bytes.data(), bytes.size(), &asset); s != lrc::Status::ok) {
    std::fprintf(stderr, "lrc_regenerate_golden: the runtime refuses today's bake: %s\n",
                 lrc::status_message(s));
    return 1;
  }
  std::vector<float> positions;
  const lrc::Status s = golden::pose_bar(asset, &positions);
  lrc::destroy_asset(asset);
  if (s != lrc::Status::ok) {
    std::fprintf(stderr, "lrc_regenerate_golden: posing the golden bar failed: %s\n", lrc::status_message(s));
    return 1;
  }
  const std::string pose = golden::format_pose(positions);
  lrc::tools::write_file_or_throw(golden::asset_path(), bytes);
  lrc::tools::write_file_or_throw(golden::pose_path(), pose);
  std::printf("wrote %s (%zu bytes) and %s (%zu vertices)\n", golden::asset_path().c_str(), bytes.size(),
              golden::pose_path().c_str(), positions.size() / 3);
  return 0;
}
