// libFuzzer target: the readers of the other files a user names as input (spec/interop.md,
// spec/format.md FMT-70 …): OBJ meshes, camera trajectories (TUM, plain, Redwood / SceneNN
// trajectory.log), intrinsics files and dataset plans. They read by path, so each input goes
// through a file in /dev/shm written on every run. Each answers bad bytes with an error that has a
// message, never a crash, an exception or a hang; what is accepted is valid (a mesh that
// Mesh::create takes, rigid poses, intrinsics in range). Run with inputs.dict.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "format/camera_poses.hpp"
#include "format/dataset_files.hpp"
#include "format/mesh_io.hpp"
#include "model/frame.hpp"
#include "model/mesh.hpp"

namespace {

[[noreturn]] void fail(const char* who, const std::string& what) {
  std::fprintf(stderr, "fuzz_inputs: %s: %s\n", who, what.c_str());
  __builtin_trap();
}

template <typename R>
void check_error(const R& r, const char* who) {
  if (!r && r.error().message.empty()) fail(who, "an error without a message");
}

std::filesystem::path temp_path(const char* extension) {
  std::error_code ec;
  const bool shm = std::filesystem::is_directory("/dev/shm", ec);  // memory-backed: no disk I/O per run
  return (shm ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path()) /
         ("sm_fuzz_inputs_" + std::to_string(::getpid()) + extension);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path obj = temp_path(".obj"), text = temp_path(".txt");
  for (const auto& path : {obj, text}) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) fail("setup", "cannot write " + path.string());
  }

  auto mesh = sm::format::read_mesh(obj);
  check_error(mesh, "read_mesh(obj)");
  if (mesh) {
    if (mesh->positions.empty()) fail("read_mesh(obj)", "a mesh without vertices was accepted");
    auto created = sm::model::Mesh::create(*mesh);
    if (!created) fail("read_mesh(obj)", "the mesh read is not a valid mesh: " + created.error().what());
  }

  for (const auto format : {sm::format::TrajectoryFormat::tum, sm::format::TrajectoryFormat::plain,
                            sm::format::TrajectoryFormat::redwood}) {
    auto trajectory = sm::format::read_trajectory(text, format);
    check_error(trajectory, "read_trajectory");
    if (trajectory)
      for (const auto& f : trajectory->frames)
        if (!sm::model::is_rigid(f.camera_to_world)) fail("read_trajectory", "a pose that is not rigid was accepted");
  }

  auto intrinsics = sm::format::read_intrinsics(text, {});
  check_error(intrinsics, "read_intrinsics");
  if (intrinsics && !sm::model::is_valid(*intrinsics)) fail("read_intrinsics", "intrinsics out of range were accepted");

  check_error(sm::format::read_dataset_plan(text), "read_dataset_plan");

  std::error_code ec;
  std::filesystem::remove(obj, ec);  // libFuzzer may end the process without running atexit
  std::filesystem::remove(text, ec);
  return 0;
}
