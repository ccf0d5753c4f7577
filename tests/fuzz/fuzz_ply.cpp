// libFuzzer target: PLY import (format/ply_binary.hpp, format/mesh_io.hpp). The in-memory pieces
// (header parser, layout, extent check, binary little-endian decoder) get the input directly;
// read_ply, which also drives OpenMesh for ASCII and big-endian bodies and only reads by path,
// gets it through a file in /dev/shm written on every run. Any damage is a corrupt_data (or
// unsupported) error; what is accepted is a valid mesh. Run with ply.dict.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>

#include "format/mesh_io.hpp"
#include "format/ply_binary.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "fuzz_ply: %s %s\n", what, detail.c_str());
  __builtin_trap();
}

void check_mesh(const sm::Result<sm::model::MeshData>& mesh, const char* who) {
  if (!mesh) {
    if (mesh.error().message.empty()) fail(who, "an error without a message");
    return;
  }
  const auto& m = *mesh;
  if (!m.colors.empty() && m.colors.size() != m.positions.size()) fail(who, "colours are not one per vertex");
  if (!m.normals.empty() && m.normals.size() != m.positions.size()) fail(who, "normals are not one per vertex");
  for (const auto& n : m.normals)
    if (!n.allFinite()) fail(who, "a non-finite normal");
  auto created = sm::model::Mesh::create(m);
  if (!created) fail(who, "the mesh read is not a valid mesh: " + created.error().what());
}

const std::filesystem::path& temp_path() {
  static const std::filesystem::path path = [] {
    std::error_code ec;
    const bool shm = std::filesystem::is_directory("/dev/shm", ec);  // memory-backed: no disk I/O per run
    auto p = (shm ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path()) /
             ("sm_fuzz_ply_" + std::to_string(::getpid()) + ".ply");
    return p;
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const std::byte> file(reinterpret_cast<const std::byte*>(data), size);
  const std::filesystem::path name("fuzz.ply");

  auto header = sm::format::parse_ply_header(file, name);
  if (header) {
    if (header->body_offset > size) fail("parse_ply_header", "the body starts past the end of the file");
    auto layout = sm::format::ply_mesh_layout(*header, name);
    if (!layout && layout.error().message.empty()) fail("ply_mesh_layout", "an error without a message");
    if (header->encoding != sm::format::PlyEncoding::ascii) {
      const sm::Status extent = sm::format::check_binary_ply_extent(*header, file, name);
      if (!extent.ok() && extent.error().message.empty()) fail("check_binary_ply_extent", "an error without a message");
    }
    if (header->encoding == sm::format::PlyEncoding::binary_little_endian)
      check_mesh(sm::format::decode_binary_ply(*header, file, name), "decode_binary_ply");
  }

  {
    std::ofstream out(temp_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) fail("cannot write", temp_path().string());
  }
  auto mesh = sm::format::read_ply(temp_path());
  std::error_code ec;
  std::filesystem::remove(temp_path(), ec);  // libFuzzer may end the process without running atexit
  check_mesh(mesh, "read_ply");
  return 0;
}
