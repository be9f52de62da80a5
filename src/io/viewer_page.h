// SPDX-License-Identifier: GPL-3.0-or-later
/// \file viewer_page.h
/// Private: the viewer's page (src/io/viewer/viewer.html with its style sheet, three.js,
/// OrbitControls and viewer.js put in at build time by cmake/embed_viewer.cmake), before
/// the writer (html_viewer.cpp) fills in its two runtime markers, `<!--delfs:title-->` and
/// `<!--delfs:scene-->`.
#pragma once

#include <string>

namespace delfs {

const std::string& viewer_page();

}  // namespace delfs
