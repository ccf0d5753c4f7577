// Binary PLY import against what reading the same bytes must cost at least (issue: mesh
// interchange). A 1.5M-vertex grid (float xyz + uchar rgb, faces `list uchar int`) is written
// once; then, median of 5 runs each:
//   baseline_plain_read     one fread of the whole file into a huge-page buffer, then a memcpy of
//                           the vertex block and of the face block into fresh huge-page arrays
//   baseline_openmesh_read  OpenMesh's own reader into a TriMesh with vertex colours
//   import_binary_ply       format::read_mesh, every count, index and coordinate checked
// and import_binary_ply / baseline_plain_read against the target of 1.5. Plain read and import
// alternate run by run.
// GCC 12 sees OpenMesh's colour property (VectorT<uchar, 3>) as maybe-uninitialised when it is
// pushed back; a false positive inside OpenMesh's headers.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "format/mesh_io.hpp"
#include "model/huge_allocator.hpp"
#include "tests/bench/bench_report.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

struct RawByte {
  RawByte() {}  // left uninitialised, as a reader's buffer would be
  std::byte value;
};

// The floor: the file's bytes into memory, and the two arrays copied out in bulk.
std::size_t plain_read(const std::filesystem::path& path, std::size_t header_bytes, std::size_t vertex_bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  SM_ASSERT(f != nullptr, path.string());
  std::fseek(f, 0, SEEK_END);
  const auto size = static_cast<std::size_t>(std::ftell(f));
  std::fseek(f, 0, SEEK_SET);
  model::HugeVector<RawByte> buffer(size);
  SM_ASSERT(std::fread(buffer.data(), 1, size, f) == size, "fread");
  std::fclose(f);
  const std::size_t face_bytes = size - header_bytes - vertex_bytes;
  model::HugeVector<RawByte> vertices(vertex_bytes), faces(face_bytes);
  std::memcpy(vertices.data(), buffer.data() + header_bytes, vertex_bytes);
  std::memcpy(faces.data(), buffer.data() + header_bytes + vertex_bytes, face_bytes);
  return static_cast<std::size_t>(faces.back().value) + static_cast<std::size_t>(vertices.back().value);
}

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;

std::size_t openmesh_read(const std::filesystem::path& path) {
  TriMesh mesh;
  mesh.request_vertex_colors();
  OpenMesh::IO::Options options;
  options += OpenMesh::IO::Options::VertexColor;
  SM_ASSERT(OpenMesh::IO::read_mesh(mesh, path.string(), options), "OpenMesh read");
  return mesh.n_vertices() + mesh.n_faces();
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = bench::quick_mode(argc, argv);
  const std::uint32_t side = quick ? 300 : 1225;  // 1225² ≈ 1.5M vertices
  testing::TempDir dir;
  const auto path = dir.path() / "grid.ply";
  std::size_t vertices = 0, faces = 0;
  {
    const auto mesh = testing::grid_mesh(side, side);
    vertices = mesh->vertex_count();
    faces = mesh->face_count();
    const Status written = format::write_ply(path, *mesh);
    SM_ASSERT(written.ok(), written.ok() ? "" : written.error().what());
  }
  const std::size_t file_bytes = std::filesystem::file_size(path);
  const std::size_t vertex_bytes = vertices * 15;
  const std::size_t header_bytes = file_bytes - vertex_bytes - faces * 13;
  std::printf("# %zu vertices, %zu faces, %.1f MB binary PLY\n", vertices, faces, file_bytes / 1e6);

  const auto plain_once = [&] { SM_ASSERT(plain_read(path, header_bytes, vertex_bytes) < 512, "plain"); };
  const auto import_once = [&] {
    auto read = format::read_mesh(path);
    SM_ASSERT(read.has_value() && read->positions.size() == vertices && read->faces.size() == faces,
              read.has_value() ? "counts" : read.error().what());
  };
  // The two are timed in turn, after one untimed run each, so that load from elsewhere on the
  // machine falls on both alike.
  plain_once();
  import_once();
  std::vector<double> plain_runs, import_runs;
  for (int run = 0; run < 5; ++run) {
    plain_runs.push_back(bench::median_seconds(1, plain_once));
    import_runs.push_back(bench::median_seconds(1, import_once));
  }
  std::sort(plain_runs.begin(), plain_runs.end());
  std::sort(import_runs.begin(), import_runs.end());
  const double plain = plain_runs[2], import = import_runs[2];

  ::omerr().disable();  // the table is the only output
  const double openmesh = bench::median_seconds(quick ? 3 : 5, [&] { SM_ASSERT(openmesh_read(path) > 0, "openmesh"); });
  ::omerr().enable();

  bench::Report report("mesh_import");
  report.figure("baseline_plain_read", plain * 1e3, "ms");
  report.figure("baseline_openmesh_read", openmesh * 1e3, "ms");
  report.figure("import_binary_ply", import * 1e3, "ms");
  report.figure("import_over_plain_read", import / plain, "x", 1.5, "lower");
  report.figure("openmesh_over_import", openmesh / import, "x");
  return 0;
}
