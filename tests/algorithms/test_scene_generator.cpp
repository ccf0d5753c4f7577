#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "algorithms/scene_generator.hpp"

using namespace sm::algo;

namespace {

SceneOptions options(std::uint64_t seed, std::size_t vertices) {
  SceneOptions o;
  o.seed = seed;
  o.target_vertices = vertices;
  return o;
}

std::uint64_t hash_bytes(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

std::uint64_t hash_scene(const SceneResult& r) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  h = hash_bytes(h, r.positions.data(), sizeof(float) * r.positions.size());
  h = hash_bytes(h, r.faces.data(), sizeof(std::uint32_t) * r.faces.size());
  h = hash_bytes(h, r.colors.data(), r.colors.size());
  h = hash_bytes(h, r.instance_of_vertex.data(), sizeof(std::int32_t) * r.instance_of_vertex.size());
  for (const auto& i : r.instances) {
    h = hash_bytes(h, i.category.data(), i.category.size());
    h = hash_bytes(h, i.model.data(), i.model.size());
    h = hash_bytes(h, i.object_to_world.data(), sizeof(double) * 16);
  }
  return h;
}

// Union-find over the mesh edges whose two vertices both satisfy `keep`.
struct Components {
  std::vector<std::uint32_t> parent;
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
};

template <typename Keep>
Components components(const SceneResult& r, Keep keep) {
  Components c;
  c.parent.resize(static_cast<std::size_t>(r.positions.rows()));
  std::iota(c.parent.begin(), c.parent.end(), 0u);
  for (Eigen::Index f = 0; f < r.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = r.faces(f, k), b = r.faces(f, (k + 1) % 3);
      if (keep(a) && keep(b)) c.parent[c.find(a)] = c.find(b);
    }
  return c;
}

// raw_category names of ScanNet v2 that the generator may use (all present in
// scannetv2-labels.combined.tsv).
const std::set<std::string> kScanNetRaw = {
    "book", "books", "bookshelf", "box", "cabinet", "ceiling", "chair", "coffee table", "cup", "desk", "door", "floor",
    "keyboard", "lamp", "monitor", "office chair", "picture", "pillow", "plant", "sofa", "table", "trash can", "wall",
    "whiteboard", "window"};

}  // namespace

TEST_CASE("GEO-2: generate_scene gives identical arrays for the same seed, whatever the thread count") {
  const SceneResult a = generate_scene(options(7, 20'000));
  SceneResult b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    b = generate_scene(options(7, 20'000));
  }
  CHECK(hash_scene(a) == hash_scene(b));
  CHECK(a.positions.rows() == b.positions.rows());
  CHECK(a.instances.size() == b.instances.size());
}

TEST_CASE("GEO-2: generate_scene gives different scenes for different seeds") {
  const SceneResult a = generate_scene(options(1, 20'000));
  const SceneResult b = generate_scene(options(2, 20'000));
  CHECK(hash_scene(a) != hash_scene(b));
  CHECK(a.room_bounds.max() != b.room_bounds.max());
}

TEST_CASE("GEO-5: the generated vertex count lands within 5 % of the target at 20k, 200k and 1M vertices") {
  for (const std::size_t n : {std::size_t{20'000}, std::size_t{200'000}, std::size_t{1'000'000}})
    for (const std::uint64_t seed : {3ull, 4ull}) {
      if (n > 20'000 && seed == 4) continue;  // keep the suite fast
      CAPTURE(n);
      CAPTURE(seed);
      const SceneResult r = generate_scene(options(seed, n));
      CHECK(std::abs(static_cast<double>(r.positions.rows()) / static_cast<double>(n) - 1.0) <= 0.05);
    }
  SceneOptions o = options(5, 200'000);
  o.hole_fraction = 0.05;  // holes are taken into account too
  const SceneResult r = generate_scene(o);
  CHECK(std::abs(static_cast<double>(r.positions.rows()) / 200'000.0 - 1.0) <= 0.05);
}

TEST_CASE("GEO-6: a generated scene is a valid mesh: indices in range, finite positions, every vertex in one instance, every instance with vertices") {
  SceneOptions o = options(11, 200'000);
  o.position_noise = 0.003;
  o.hole_fraction = 0.02;
  o.broken_thin_parts = 0.3;
  o.ceiling = true;
  const SceneResult r = generate_scene(o);
  const auto V = static_cast<std::size_t>(r.positions.rows());
  REQUIRE(V > 0);
  CHECK(r.colors.rows() == r.positions.rows());
  CHECK(static_cast<std::size_t>(r.instance_of_vertex.size()) == V);
  CHECK(r.positions.allFinite());
  CHECK((r.faces.array() < static_cast<std::uint32_t>(V)).all());
  std::vector<bool> used(V, false);
  for (Eigen::Index f = 0; f < r.faces.rows(); ++f) {
    CHECK_MESSAGE((r.faces(f, 0) != r.faces(f, 1) && r.faces(f, 1) != r.faces(f, 2) && r.faces(f, 0) != r.faces(f, 2)),
                  "degenerate face");
    for (int k = 0; k < 3; ++k) used[r.faces(f, k)] = true;
  }
  CHECK(std::count(used.begin(), used.end(), false) == 0);  // no unreferenced vertex
  std::vector<std::size_t> count(r.instances.size(), 0);
  for (Eigen::Index v = 0; v < r.instance_of_vertex.size(); ++v) {
    const std::int32_t i = r.instance_of_vertex[v];
    REQUIRE(i >= 0);
    REQUIRE(static_cast<std::size_t>(i) < r.instances.size());
    ++count[static_cast<std::size_t>(i)];
  }
  for (std::size_t i = 0; i < r.instances.size(); ++i) {
    CAPTURE(r.instances[i].model);
    CHECK(r.instances[i].id == static_cast<std::int32_t>(i));
    CHECK(count[i] > 0);
    CHECK(count[i] == r.instances[i].vertex_count);
  }
}

TEST_CASE("GEO-4: generated instances use ScanNet v2 raw categories from the generator's list") {
  const auto listed = scene_categories();
  CHECK(std::is_sorted(listed.begin(), listed.end()));
  for (const auto c : listed) CHECK(kScanNetRaw.contains(std::string(c)));
  // Checked against the real label map too, where the shared data is present.
  if (const char* src = std::getenv("SM_SOURCE_DIR")) {
    std::ifstream tsv(std::string(src) + "/../shared/data/scannet/meta/scannetv2-labels.combined.tsv");
    if (tsv) {
      std::set<std::string> raw;
      std::string line;
      while (std::getline(tsv, line)) {
        std::istringstream row(line);
        std::string id, name;
        std::getline(row, id, '\t');
        std::getline(row, name, '\t');
        raw.insert(name);
      }
      for (const auto c : listed) CHECK_MESSAGE(raw.contains(std::string(c)), std::string(c));
    }
  }
  std::set<std::string> seen;
  for (const std::uint64_t seed : {1ull, 2ull, 3ull, 4ull}) {
    const SceneResult r = generate_scene(options(seed, 20'000));
    for (const auto& i : r.instances) {
      CHECK(std::find(listed.begin(), listed.end(), i.category) != listed.end());
      seen.insert(i.category);
    }
    CHECK(std::count_if(r.instances.begin(), r.instances.end(), [](const auto& i) { return i.category == "floor"; }) == 1);
    CHECK(std::count_if(r.instances.begin(), r.instances.end(), [](const auto& i) { return i.category == "wall"; }) == 4);
    CHECK(std::count_if(r.instances.begin(), r.instances.end(), [](const auto& i) { return i.category == "door"; }) == 1);
    const auto windows = std::count_if(r.instances.begin(), r.instances.end(), [](const auto& i) { return i.category == "window"; });
    CHECK(windows >= 1);
    CHECK(windows <= 2);
  }
  CHECK(seen.size() >= 15);  // a furnished room, not a few boxes
}

TEST_CASE("GEO-3: chairs stand on the floor: the mesh connects their legs to the floor") {
  int chairs = 0;
  for (const std::uint64_t seed : {1ull, 6ull}) {
    const SceneResult r = generate_scene(options(seed, 200'000));
    std::int32_t floor = -1;
    for (const auto& i : r.instances)
      if (i.category == "floor") floor = i.id;
    REQUIRE(floor >= 0);
    for (const auto& chair : r.instances) {
      if (chair.category != "chair" && chair.category != "office chair") continue;
      if (chair.world_bounds.min().z() > 0.0) continue;  // not standing on the floor (never, today)
      ++chairs;
      CAPTURE(seed);
      CAPTURE(chair.model);
      auto keep = [&](std::uint32_t v) {
        const std::int32_t i = r.instance_of_vertex[v];
        return i == floor || i == chair.id;
      };
      Components c = components(r, keep);
      std::uint32_t any_floor = 0;
      while (r.instance_of_vertex[any_floor] != floor) ++any_floor;
      const std::uint32_t floor_root = c.find(any_floor);
      // Every chair vertex near the floor (the feet) is connected to the floor's component.
      std::size_t feet = 0, joined = 0;
      for (std::uint32_t v = 0; v < static_cast<std::uint32_t>(r.positions.rows()); ++v) {
        if (r.instance_of_vertex[v] != chair.id || r.positions(v, 2) > 0.04f) continue;
        ++feet;
        joined += c.find(v) == floor_root;
      }
      CHECK(feet > 0);
      CHECK(joined == feet);
    }
  }
  CHECK(chairs >= 4);
}

TEST_CASE("scenes hold several instances of one model in different poses, and variants of a category") {
  int repeated = 0;
  std::map<std::string, std::set<std::string>> models_of_category;
  for (const std::uint64_t seed : {1ull, 2ull, 3ull, 4ull, 5ull}) {
    const SceneResult r = generate_scene(options(seed, 20'000));
    std::map<std::string, std::vector<const SceneInstance*>> by_model;
    for (const auto& i : r.instances) {
      if (i.model.starts_with("room/") || i.model.starts_with("books/")) continue;
      by_model[i.model].push_back(&i);
      models_of_category[i.category].insert(i.model);
    }
    for (const auto& [model, list] : by_model) {
      if (list.size() < 3) continue;
      ++repeated;
      // Same model, different poses.
      std::set<std::array<long, 3>> places;
      for (const auto* i : list) {
        const Eigen::Vector3d t = i->object_to_world.translation() * 100;
        places.insert({std::lround(t.x()), std::lround(t.y()), std::lround(t.z())});
      }
      CHECK(places.size() == list.size());
    }
  }
  CHECK(repeated >= 3);
  CHECK(models_of_category["chair"].size() >= 2);
}

TEST_CASE("GEO-1, GEO-7: missing back faces leave no surface outside the walls or under the floor, and without them the walls are closed") {
  const SceneResult inside = generate_scene(options(8, 20'000));
  const Eigen::AlignedBox3d room = inside.room_bounds;
  CHECK(room.max().x() >= 4.0);
  CHECK(room.max().x() <= 8.0);
  CHECK(room.max().y() >= 3.0);
  CHECK(room.max().y() <= 6.0);
  CHECK(room.max().z() >= 2.5);
  CHECK(room.max().z() <= 3.0);
  const double t = inside.wall_thickness;
  for (Eigen::Index v = 0; v < inside.positions.rows(); ++v) {
    const Eigen::Vector3d p = inside.positions.row(v).cast<double>().transpose();
    CHECK(p.z() > -t);
    CHECK(p.x() > -t);
    CHECK(p.y() > -t);
    CHECK(p.x() < room.max().x() + t);
    CHECK(p.y() < room.max().y() + t);
    CHECK(p.z() <= room.max().z() + 1e-4);
  }
  SceneOptions o = options(8, 20'000);
  o.missing_back_faces = false;
  const SceneResult closed = generate_scene(o);
  std::size_t outer = 0, under = 0;
  for (Eigen::Index v = 0; v < closed.positions.rows(); ++v) {
    outer += closed.positions(v, 0) < -0.99 * closed.wall_thickness;
    under += closed.positions(v, 2) < -0.99 * closed.wall_thickness;
  }
  CHECK(outer > 0);
  CHECK(under > 0);
}

TEST_CASE("generated faces point out of the solids: the floor faces up, the ceiling down") {
  SceneOptions o = options(9, 20'000);
  o.ceiling = true;
  const SceneResult r = generate_scene(o);
  std::int32_t floor = -1, ceiling = -1;
  for (const auto& i : r.instances) {
    if (i.category == "floor") floor = i.id;
    if (i.category == "ceiling") ceiling = i.id;
  }
  REQUIRE(floor >= 0);
  REQUIRE(ceiling >= 0);
  double up = 0, down = 0;
  for (Eigen::Index f = 0; f < r.faces.rows(); ++f) {
    const Eigen::Vector3f a = r.positions.row(r.faces(f, 0)), b = r.positions.row(r.faces(f, 1)),
                          c = r.positions.row(r.faces(f, 2));
    const Eigen::Vector3f n = (b - a).cross(c - a);
    const std::int32_t i = r.instance_of_vertex[r.faces(f, 0)];
    if (i == floor && r.instance_of_vertex[r.faces(f, 1)] == floor && r.instance_of_vertex[r.faces(f, 2)] == floor) up += n.z();
    if (i == ceiling && r.instance_of_vertex[r.faces(f, 1)] == ceiling && r.instance_of_vertex[r.faces(f, 2)] == ceiling) down += n.z();
  }
  CHECK(up > 0.5 * r.room_bounds.max().x() * r.room_bounds.max().y());  // |n| = 2 · area: over a quarter of the floor
  CHECK(down < 0);
}

TEST_CASE("GEO-8, GEO-9: scan defects: holes remove about the requested surface, noise has about the requested sigma, broken parts shrink thin parts") {
  SceneOptions o = options(10, 200'000);
  const SceneResult clean = generate_scene(o);
  o.hole_fraction = 0.04;
  const SceneResult holed = generate_scene(o);
  CHECK(clean.removed_surface_fraction == 0.0);
  CHECK(holed.removed_surface_fraction >= 0.035);
  CHECK(holed.removed_surface_fraction <= 0.05);

  o = options(10, 200'000);
  o.position_noise = 0.004;
  const SceneResult noisy = generate_scene(o);
  // The floor lies at z = 0 before noise: its vertices' z spread is the noise.
  double sum = 0, sum2 = 0, n = 0;
  const auto floor_id = [](const SceneResult& r) {
    for (const auto& i : r.instances)
      if (i.category == "floor") return i.id;
    return -1;
  };
  const std::int32_t floor = floor_id(noisy);
  for (Eigen::Index v = 0; v < noisy.positions.rows(); ++v) {
    if (noisy.instance_of_vertex[v] != floor) continue;
    const float x = noisy.positions(v, 0), y = noisy.positions(v, 1), z = noisy.positions(v, 2);
    if (x < 0.3f || y < 0.3f || x > noisy.room_bounds.max().x() - 0.3 || y > noisy.room_bounds.max().y() - 0.3 || std::abs(z) > 0.015f) continue;
    sum += z, sum2 += z * z, n += 1;
  }
  REQUIRE(n > 1000);
  const double sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  CHECK(sigma == doctest::Approx(0.004).epsilon(0.25));

  // The same layout with every thin part broken: chairs lose (parts of) their legs, so fewer of
  // their vertices lie near the floor.
  o = options(10, 200'000);
  o.broken_thin_parts = 1.0;
  const SceneResult broken = generate_scene(o);
  CHECK(broken.room_bounds.max() == clean.room_bounds.max());
  auto feet_share = [](const SceneResult& r) {
    double chair = 0, low = 0;
    for (Eigen::Index v = 0; v < r.positions.rows(); ++v) {
      if (r.instances[static_cast<std::size_t>(r.instance_of_vertex[v])].category != "chair") continue;
      chair += 1;
      low += r.positions(v, 2) < 0.3f;
    }
    return chair > 0 ? low / chair : 0.0;
  };
  CHECK(feet_share(clean) > 0.05);
  CHECK(feet_share(broken) < 0.7 * feet_share(clean));
}

TEST_CASE("SceneOptions::validate rejects out-of-range options and generate_scene refuses them") {
  CHECK(SceneOptions{}.validate().empty());
  SceneOptions o;
  o.target_vertices = 5'000;
  CHECK(!o.validate().empty());
  o.target_vertices = 4'000'000;
  CHECK(!o.validate().empty());
  o = SceneOptions{};
  o.position_noise = -0.001;
  CHECK(!o.validate().empty());
  o.position_noise = std::nan("");
  CHECK(!o.validate().empty());
  o = SceneOptions{};
  o.hole_fraction = 0.6;
  CHECK(!o.validate().empty());
  o = SceneOptions{};
  o.broken_thin_parts = 1.5;
  CHECK(!o.validate().empty());
  CHECK_THROWS_AS(generate_scene(o), std::invalid_argument);
}
