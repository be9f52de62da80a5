// SPDX-License-Identifier: GPL-3.0-or-later
// Reading whole files, and choosing a reader by extension.
#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include "delfs/io.h"
#include "io/text_scanner.h"

namespace delfs {
namespace {

Error cannot_open(const std::string& path, std::string message) {
  Error error;
  error.kind = PlcError::kCannotOpen;
  error.file = path;
  error.message = std::move(message);
  if (!error.message.empty() && error.message.back() != '.') error.message += '.';
  return error;
}

Error unsupported(const std::string& path, std::string_view expected) {
  const std::string extension = std::filesystem::path(path).extension().string();
  Error error;
  error.kind = PlcError::kUnsupportedFormat;
  error.file = path;
  error.message =
      extension.empty()
          ? fmt::format("the file name has no extension, so its format is unknown; expected {}.",
                        expected)
          : fmt::format("the extension '{}' is not a supported format; expected {}.", extension,
                        expected);
  return error;
}

}  // namespace

Result<std::string> read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return cannot_open(path, "cannot open the file, because it is a directory");
  }
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) {
    return cannot_open(path, fmt::format("cannot open the file ({})", std::strerror(errno)));
  }
  std::string data;
  char buffer[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) data.append(buffer, got);
  if (std::ferror(file.get())) {
    return cannot_open(path, fmt::format("cannot read the file ({})", std::strerror(errno)));
  }
  return data;
}

Result<InputDimension> detect_dimension(const std::string& path) {
  const std::string extension = io_detail::lower_extension(path);
  if (extension == ".smesh" || extension == ".off" || extension == ".stl") {
    return InputDimension::k3;
  }
  if (extension != ".poly" && extension != ".node") {
    return unsupported(path, ".poly, .node, .smesh, .off or .stl");
  }
  auto text = read_file(path);
  if (!text) return text.error();
  return io_detail::catch_read_failure([&]() -> Result<InputDimension> {
    io_detail::TextScanner in(*text, path, ReadLimits{});
    if (!in.next()) io_detail::fail_empty(in);
    // Triangle and TetGen share .poly and .node; only the header's dimension tells them
    // apart, so a header without one cannot be assigned to either, except a .poly whose
    // bare "0" says its points are in NAME.node: that file's header tells (both programs
    // read the points, and TetGen its dimension, from there).
    if (in.size() == 1 && extension == ".poly" && io_detail::parse_integer(in.field(0)) == 0) {
      const std::string node_path = io_detail::companion_path(path, ".node");
      auto node = io_detail::read_companion(node_path, path);
      if (!node) return node.error();
      io_detail::TextScanner nodes(*node, node_path, ReadLimits{});
      if (!nodes.next()) io_detail::fail_empty(nodes);
      if (nodes.size() < 2) {
        nodes.fail_here(PlcError::kBadDimension,
                        fmt::format("the first record gives no dimension, so it is unknown "
                                    "whether {} and its points are 2D (Triangle) or 3D (TetGen)",
                                    path));
      }
      const std::int64_t dimension =
          nodes.integer(1, [] { return std::string("the dimension"); });
      if (dimension == 2) return InputDimension::k2;
      if (dimension == 3) return InputDimension::k3;
      nodes.fail_here(PlcError::kBadDimension,
                      fmt::format("the first record gives dimension {}, expected 2 (Triangle) "
                                  "or 3 (TetGen)",
                                  dimension));
    }
    if (in.size() < 2) {
      in.fail_here(PlcError::kBadDimension,
                   "the first record gives no dimension, so it is unknown whether the file "
                   "is 2D (Triangle) or 3D (TetGen)");
    }
    const std::int64_t dimension = in.integer(1, [] { return std::string("the dimension"); });
    if (dimension == 2) return InputDimension::k2;
    if (dimension == 3) return InputDimension::k3;
    in.fail_here(PlcError::kBadDimension,
                 fmt::format("the first record gives dimension {}, expected 2 (Triangle) or 3 "
                             "(TetGen)",
                             dimension));
  });
}

Result<Plc2> read_plc2(const std::string& path, const Read2Options& options) {
  const std::string extension = io_detail::lower_extension(path);
  if (extension == ".poly") return read_triangle_poly(path, options);
  if (extension == ".node") return read_triangle_node(path, options);
  return unsupported(path, ".poly or .node for a 2D PLC");
}

Result<Plc2> read_plc2(const std::string& path, const ReadLimits& limits) {
  return read_plc2(path, Read2Options{limits});
}

Result<Plc3> read_plc3(const std::string& path, const Read3Options& options) {
  const std::string extension = io_detail::lower_extension(path);
  if (extension == ".poly") return read_tetgen_poly(path, options);
  if (extension == ".smesh") return read_tetgen_smesh(path, options);
  if (extension == ".off") return read_off(path, options);
  if (extension == ".stl") return read_stl(path, options);
  if (extension == ".node") return io_detail::read_tetgen_node(path, options);
  return unsupported(path, ".poly, .smesh, .off, .stl or .node for a 3D PLC");
}

}  // namespace delfs
