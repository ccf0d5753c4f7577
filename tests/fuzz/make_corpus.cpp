// Writes the seed corpora of the fuzz targets: valid documents, journals, op-log lines and PLY
// files, small enough that the fuzzers run fast on them and varied enough that every op kind,
// section and PLY encoding is present.
//
//   sm_fuzz_make_corpus <dir>   →   <dir>/fuzz_document/, fuzz_journal/, fuzz_oplog/, fuzz_ply/, fuzz_interop/
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "format/document_file.hpp"
#include "format/journal.hpp"
#include "format/mesh_io.hpp"
#include "format/oplog.hpp"
#include "tests/support/random_edits.hpp"
#include "tests/support/scenes.hpp"

using namespace sm;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "make_corpus: %s\n", what.c_str());
  std::exit(1);
}

void write(const fs::path& path, std::span<const std::byte> bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) die("cannot write " + path.string());
}
void write(const fs::path& path, const std::string& text) { write(path, std::as_bytes(std::span(text))); }

// Random edits on a segmented grid, with undos and redos, as tests/format/test_document_file.cpp
// builds them. `first` is the number of changes segmented_grid made itself.
ops::History random_history(std::uint64_t seed, int changes, std::uint32_t side, std::uint32_t frames,
                            std::size_t* first = nullptr) {
  auto h = testing::segmented_grid(side, side, 2, 2, frames, seed);
  if (first) *first = h.changes().size();
  testing::RandomEditor editor(seed + 1, side, side);
  std::mt19937_64 rng(seed + 2);
  for (int i = 0; i < changes; ++i) {
    if (rng() % 8 == 0 && h.can_undo()) {
      if (!h.undo(testing::meta(""))) die("undo failed");
    } else if (rng() % 8 == 1 && h.can_redo()) {
      if (!h.redo(testing::meta(""))) die("redo failed");
    } else {
      auto done = h.edit(testing::meta("edit", rng() % 4 == 0 ? "g" : ""), [&](ops::ChangeBuilder& b) -> Status {
        editor.edit(b);
        return Status{};
      });
      if (!done) die("edit failed: " + done.error().what());
    }
  }
  return h;
}

void documents(const fs::path& dir) {
  struct Seed {
    std::uint64_t seed;
    int changes;
    std::uint32_t side, frames;
  };
  for (const Seed& s : {Seed{1, 0, 4, 0}, Seed{2, 6, 6, 1}, Seed{3, 20, 8, 2}, Seed{4, 40, 8, 1}, Seed{5, 12, 4, 1},
                        Seed{6, 150, 4, 1}}) {
    auto image = format::encode_document(random_history(s.seed, s.changes, s.side, s.frames), {1, 0});
    if (!image) die("encode_document: " + image.error().what());
    write(dir / ("doc_" + std::to_string(s.seed) + ".smk"), *image);
  }
  // No segmentation and no history at all.
  auto bare = format::encode_document(ops::History(model::Document(testing::grid_mesh(3, 3))), {1, 0});
  if (!bare) die("encode_document: " + bare.error().what());
  write(dir / "doc_bare.smk", *bare);
}

void journals(const fs::path& dir) {
  for (std::uint64_t seed : {11, 12, 13, 14}) {
    std::size_t first = 0;
    const int edits = seed == 11 ? 1 : seed == 12 ? 4 : seed == 13 ? 10 : 60;
    auto h = random_history(seed, edits, seed == 14 ? 4 : 6, seed >= 13 ? 1 : 0, &first);
    const auto& changes = h.changes();
    const model::Uuid base = first == 0 ? model::Uuid{} : changes[first - 1].id;
    auto image = format::encode_journal_header(base);
    for (std::size_t i = first; i < changes.size(); ++i) {
      auto record = format::encode_journal_record(changes[i]);
      image.insert(image.end(), record.begin(), record.end());
    }
    write(dir / ("journal_" + std::to_string(seed) + ".journal"), image);
    if (seed == 12) {  // a torn tail, as a crash leaves it
      image.resize(image.size() - 5);
      write(dir / "journal_torn.journal", image);
    }
  }
  write(dir / "journal_empty.journal", format::encode_journal_header(model::Uuid{}));
}

// The op kinds in `changes`, by name.
std::set<std::string> op_kinds(std::span<const ops::Change> changes) {
  std::set<std::string> kinds;
  for (const auto& c : changes)
    for (const auto& op : c.ops) kinds.insert(std::string(ops::op_name(op)));
  return kinds;
}

void oplogs(const fs::path& dir) {
  // A long history, of which the first changes are kept, and then the first change of every op
  // kind not yet seen (mask edits and label deletions are rare in a random history).
  auto h = random_history(21, 400, 6, 1);
  const auto& changes = h.changes();
  std::set<std::string> seen;
  std::string log = "# scenemark op log\n\n";
  int written = 0;
  for (std::size_t i = 0; i < changes.size(); ++i) {
    const auto kinds = op_kinds(std::span(&changes[i], 1));
    const bool fresh = std::any_of(kinds.begin(), kinds.end(), [&](const std::string& k) { return !seen.count(k); });
    if (i >= 16 && !fresh) continue;
    seen.insert(kinds.begin(), kinds.end());
    const std::string line = format::change_to_json(changes[i]);
    write(dir / ("change_" + std::to_string(i) + ".json"), line);
    if (written++ < 12) log += line + "\n";
  }
  write(dir / "log.jsonl", log);
  if (seen.size() < op_kinds(changes).size()) die("an op kind is missing from the op-log seeds");
}

// A small PLY of any encoding and layout, written by hand so that ASCII, big-endian, normals,
// alpha, quads and odd types are all present (format::write_ply writes only one layout).
struct PlySpec {
  const char* encoding;  // "ascii", "binary_little_endian", "binary_big_endian"
  bool normals = false, colors = false, alpha = false, quads = false, doubles = false;
};

std::string ply(const PlySpec& spec) {
  const int n = 3;  // n × n vertices
  const bool ascii = std::strcmp(spec.encoding, "ascii") == 0;
  const bool big = std::strcmp(spec.encoding, "binary_big_endian") == 0;
  const char* real = spec.doubles ? "double" : "float";
  std::string out = std::string("ply\nformat ") + spec.encoding + " 1.0\ncomment fuzz seed\nelement vertex " +
                    std::to_string(n * n) + "\nproperty " + real + " x\nproperty " + real + " y\nproperty " + real + " z\n";
  if (spec.normals) out += std::string("property ") + real + " nx\nproperty " + real + " ny\nproperty " + real + " nz\n";
  if (spec.colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (spec.alpha) out += "property uchar alpha\n";
  const int faces = spec.quads ? (n - 1) * (n - 1) : 2 * (n - 1) * (n - 1);
  out += "element face " + std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";

  auto bytes = [&](const void* p, std::size_t size) {
    std::string b(static_cast<const char*>(p), size);
    if (big) std::reverse(b.begin(), b.end());
    out += b;
  };
  auto real_value = [&](double v) {
    if (ascii) {
      out += std::to_string(v) + " ";
    } else if (spec.doubles) {
      bytes(&v, 8);
    } else {
      const float f = static_cast<float>(v);
      bytes(&f, 4);
    }
  };
  auto byte_value = [&](int v) {
    if (ascii) out += std::to_string(v) + " ";
    else out += static_cast<char>(v);
  };
  auto int_value = [&](std::int32_t v) {
    if (ascii) out += std::to_string(v) + " ";
    else bytes(&v, 4);
  };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      real_value(x * 0.5);
      real_value(y * 0.5);
      real_value(0.25 * x * y);
      if (spec.normals) {
        real_value(0.0);
        real_value(0.0);
        real_value(1.0);
      }
      if (spec.colors) {
        byte_value(40 * x);
        byte_value(40 * y);
        byte_value(200);
      }
      if (spec.alpha) byte_value(255);
      if (ascii) out += "\n";
    }
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x, b = a + 1, c = a + n + 1, d = a + n;
      if (spec.quads) {
        byte_value(4);
        for (int v : {a, b, c, d}) int_value(v);
      } else {
        byte_value(3);
        for (int v : {a, b, c}) int_value(v);
        if (ascii) out += "\n";
        byte_value(3);
        for (int v : {a, c, d}) int_value(v);
      }
      if (ascii) out += "\n";
    }
  return out;
}

void plys(const fs::path& dir) {
  write(dir / "le_plain.ply", ply({"binary_little_endian"}));
  write(dir / "le_full.ply", ply({"binary_little_endian", true, true, true, true, false}));
  write(dir / "le_double.ply", ply({"binary_little_endian", true, false, false, false, true}));
  write(dir / "be_colors.ply", ply({"binary_big_endian", false, true, false, false, false}));
  write(dir / "be_full.ply", ply({"binary_big_endian", true, true, true, true, false}));
  write(dir / "ascii_plain.ply", ply({"ascii"}));
  write(dir / "ascii_full.ply", ply({"ascii", true, true, true, true, false}));
  // What the project itself writes.
  auto mesh = testing::grid_mesh(3, 3);
  if (Status s = format::write_ply(dir / "written.ply", *mesh); !s) die("write_ply: " + s.error().what());
  std::vector<model::Rgb8> colors(mesh->vertex_count(), model::Rgb8{10, 200, 30});
  if (Status s = format::write_ply(dir / "written_colors.ply", *mesh, colors); !s)
    die("write_ply: " + s.error().what());
}

// ScanNet's JSON (both params styles, the traps of real files), SceneNN's XML, label tables.
void interop(const fs::path& dir) {
  write(dir / "segs_strings.json", R"({"params":{"kThresh":"0.0001","segMinVerts":"20"},"sceneId":"scene0000_00","segIndices":[5,5,5,12,12,"7",7]})");
  write(dir / "segs_numbers.json", R"({"params":{"kThresh":0.01,"segMinVerts":20},"sceneId":"/scannet_scene0000_00_vh_clean_2","segIndices":[0,0,1,1]})");
  write(dir / "aggregation.json",
        R"({"sceneId":"scannet.scene0000_00","appId":"Aggregator.v1","segGroups":[{"id":0,"objectId":1,"segments":[5,12],"label":"chair"},)"
        R"({"id":0,"objectId":1,"segments":[12,5],"label":"chair"},{"id":1,"objectId":2,"segments":["7"],"label":"back\\slash"}],)"
        R"("segmentsFile":"scene0000_00_vh_clean_2.0.010000.segs.json"})");
  write(dir / "scenenn.xml", "<?xml version=\"1.0\"?>\n<annotation>\n  <label id=\"3\" nyu_class=\"prop\" text=\"mug\" "
                             "aabbox=\"0 0 0 1 1 1\" obbox=\"0.5 0.5 0.5 1 1 1 0 0 0 1\" />\n  <label id=\"3\" text=\"\"/>\n</annotation>\n");
  write(dir / "labels_v2.tsv", "id\traw_category\tcategory\tcount\tnyu40id\n1\twall\twall\t8277\t1\n203\tstorage\tstorage\t8\t\n");
  write(dir / "labels_v1.tsv", "id\tcategory\tcount\tnyuId\tnyu40id\r\n1\twall\t7274\t21\t1\r\n");
  write(dir / "labels.txt", "wall\nchair\n\nlamp\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus dir>\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  for (const char* target : {"fuzz_document", "fuzz_journal", "fuzz_oplog", "fuzz_ply", "fuzz_interop"})
    fs::create_directories(root / target);
  documents(root / "fuzz_document");
  journals(root / "fuzz_journal");
  oplogs(root / "fuzz_oplog");
  plys(root / "fuzz_ply");
  interop(root / "fuzz_interop");
  return 0;
}
