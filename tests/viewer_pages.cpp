// SPDX-License-Identifier: GPL-3.0-or-later
// Writes the viewer pages of the browser test (tests/viewer/test_browser.py) into the
// folder given as the argument: one NAME.html per scene of viewer_scenes.h, and
// expect.json with the colours the pictures must hold (colour_map.h's thin_colour at 0,
// 0.5 and 1, computed here so that the test does not copy the table).
//   viewer-pages DIR
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "delfs/output_stream.h"
#include "delfs/picture.h"
#include "io/colour_map.h"
#include "viewer_scenes.h"

int main(int argc, char** argv) {
  using namespace delfs;
  if (argc != 2) {
    std::cerr << "usage: viewer-pages DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  const std::pair<const char*, PictureScene> pages[] = {
      {"three-squares-2d", viewer_test::three_squares_2d()},
      {"cube-3d", viewer_test::cube_3d()},
      {"cube-far-3d", viewer_test::cube_3d(1e9)},
      {"one-triangle-3d", viewer_test::one_triangle_3d()},
      {"empty", viewer_test::empty_scene()},
  };
  for (const auto& [name, scene] : pages) {
    AtomicFileStream out(dir + "/" + name + ".html");
    write_html_viewer(out, scene);
    if (const std::string error = out.commit(); !error.empty()) {
      std::cerr << error << "\n";
      return 1;
    }
  }
  std::ofstream expect(dir + "/expect.json");
  const auto rgb = [](double t) {
    const Rgb c = thin_colour(t);
    return "[" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + "]";
  };
  expect << "{\"thin\": " << rgb(0) << ", \"middle\": " << rgb(0.5) << ", \"thick\": " << rgb(1) << "}\n";
  return expect ? 0 : 1;
}
