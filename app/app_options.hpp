#pragma once
// What scenemark-app was asked to do on its command line.

#include <string>
#include <vector>

#include "model/error.hpp"

namespace sm::app {

struct AppOptions {
  std::string document;     // .smk to open, or a .ply/.obj mesh or ScanNet scan folder to import beside itself
  std::string self_test;    // a script of input events to play (tests, docs screenshots)
  std::string bench_out;    // --bench FILE: measure and write "metric value" lines to FILE
  long long bench_launch_ns = 0;  // --bench-launch NS: steady clock when the bench driver forked
  int width = 1280, height = 860;  // initial window size
  bool help = false;               // --help / -h: print the usage and the controls, exit 0 (APP-39)

  static constexpr const char* kUsage =
      "usage: scenemark-app [DOC.smk | MESH.ply | MESH.obj | SCANNET_DIR] [--size WxH] [--self-test SCRIPT]\n"
      "                     [--bench FILE [--bench-launch NS]] [--help]\n";
};

Result<AppOptions> parse_app_options(const std::vector<std::string>& args);

}  // namespace sm::app
