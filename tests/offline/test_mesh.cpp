#include "lrc/offline/mesh.hpp"

#include <doctest/doctest.h>

TEST_CASE("bounding box diagonal of a unit cube's corners is sqrt(3)") {
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 1, 1}, {0.5, 0.2, 0.9}};
  CHECK(lrc::offline::bounding_box_diagonal(p) == doctest::Approx(std::sqrt(3.0)));
  CHECK(lrc::offline::bounding_box_diagonal({}) == 0.0);
}
