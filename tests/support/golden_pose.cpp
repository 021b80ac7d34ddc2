#include "support/golden_pose.hpp"

#include "support/pose_buffers.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

namespace lrc::test::golden {

std::string asset_path() { return std::string(LRC_TEST_DATA) + "/golden-bar-v1.lrc"; }
std::string pose_path() { return std::string(LRC_TEST_DATA) + "/golden-bar-v1-pose.txt"; }

Status pose_bar(const Asset* asset, std::vector<float>* positions) {
  PoseBuffers b(asset);
  const float axis[3] = {1, 0, 0};
  for (HandleTransform& h : b.handles) h = transform_axis_angle(axis, 0.5f);
  const Status s = b.job().run();
  *positions = b.positions;
  return s;
}

std::string format_pose(const std::vector<float>& positions) {
  std::string out =
      "# golden-bar-v1.lrc posed: handle \"tip\" turned 0.5 rad about x, linear blend, normalized.\n"
      "# One line per render vertex. Written by lrc_regenerate_golden, never by a test.\n";
  char line[128];
  for (size_t k = 0; k + 2 < positions.size(); k += 3) {
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", double(positions[k]), double(positions[k + 1]),
                  double(positions[k + 2]));
    out += line;
  }
  return out;
}

bool parse_pose(const std::string& text, std::vector<float>* positions, std::string* error) {
  positions->clear();
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    float x, y, z;
    std::string rest;
    if (!(fields >> x >> y >> z) || (fields >> rest)) {
      *error = "line " + std::to_string(number) + ": expected three numbers, got \"" + line + "\"";
      return false;
    }
    positions->insert(positions->end(), {x, y, z});
  }
  return true;
}

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace lrc::test::golden
