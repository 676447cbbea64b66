#pragma once
// The WebGL library that `mrfmesh view` inlines into its pages: three.js (MIT licence, pinned
// in viewer/package.json, installed with `npm ci`) and its OrbitControls, embedded at build
// time (cmake/embed_viewer.cmake). Empty when the build found no viewer/node_modules.
#include <string_view>

namespace mrfmesh::cli {

std::string_view three_js();
std::string_view orbit_controls_js();

}  // namespace mrfmesh::cli
