// The furnishing: groups of furniture placed without collisions — a table with identical chairs
// around it, desks with office chairs and clutter, a sofa corner, bookshelves with books,
// cabinets, plants, boxes, wall pictures.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include "algorithms/scene_layout.hpp"

namespace sm::algo::scene::layout {

void Builder::table_group() {
  static const char* tables[] = {"rect-a", "rect-b", "round-a"};
  static const char* chairs[] = {"armless-a", "armless-b", "arms-a"};
  const Model table = make_table(tables[rng.index(3)]);
  const Model chair = make_chair(chairs[rng.index(rng.chance(0.8) ? 2 : 3)]);
  const Eigen::AlignedBox3f tb = table.bounds();
  const bool round = table.name == "table/round-a";
  const std::vector<int> table_slots = {material(wood(rng)), material(table.name == "table/rect-b" ? metal(rng) : wood(rng))};
  const std::vector<int> chair_slots = {material(chair.name == "chair/armless-b" ? metal(rng) : wood(rng)),
                                        material(chair.name == "chair/armless-b" ? plastic(rng) : fabric(rng))};
  for (int attempt = 0; attempt < 40; ++attempt) {
    const double yaw = (W >= D ? 0.0 : kPi / 2) + rng.uniform(-0.06, 0.06);
    const Eigen::Vector3d c(rng.uniform(1.0, W - 1.0), rng.uniform(1.0, D - 1.0), 0.0);
    const Eigen::Isometry3d tp = pose_of(yaw, c);
    std::vector<Eigen::Isometry3d> chair_poses;
    auto seat = [&](double x, double y, double face) {  // chair at table-local (x, y) facing angle `face`
      const double jitter = rng.chance(0.25) ? rng.uniform(-0.7, 0.7) : rng.uniform(-0.15, 0.15);
      chair_poses.push_back(tp * pose_of(face + jitter, Eigen::Vector3d(x, y, 0)));
    };
    if (round) {
      const int n = 3 + rng.index(3);
      const double r0 = tb.max().x() + rng.uniform(0.0, 0.1);
      for (int i = 0; i < n; ++i) {
        const double a = 2 * kPi * i / n + 0.3;
        const double r = r0 + rng.uniform(-0.05, 0.25);
        seat(r * std::cos(a), r * std::sin(a), a + kPi / 2);
      }
    } else {
      const double len = tb.max().x(), dep = tb.max().y();
      const int per_side = std::clamp(static_cast<int>((2 * len - 0.2) / 0.55), 1, 3);
      const double spacing = (2 * len - 0.2) / per_side;
      for (const double side : {-1.0, 1.0})
        for (int i = 0; i < per_side; ++i) {
          const double x = -len + 0.1 + spacing * (i + 0.5);
          seat(x, side * (dep + rng.uniform(-0.02, 0.3)), side > 0 ? kPi : 0.0);
          if (pushes && pushes->chance(0.6)) push_in(chair_poses.back(), tp, x, side, pushed_in_distance(table, chair));
        }
      if (rng.chance(0.5))
        for (const double side : {-1.0, 1.0}) seat(side * (len + rng.uniform(0.0, 0.3)), 0.0, side > 0 ? kPi / 2 : -kPi / 2);
    }
    std::vector<Footprint> fs{footprint(table, tp)};
    for (const auto& p : chair_poses) fs.push_back(footprint(chair, p));
    if (!free(fs, 0.1)) continue;
    // Chairs must not collide with one another (they may tuck under the table).
    bool clash = false;
    for (std::size_t i = 1; i < fs.size() && !clash; ++i)
      for (std::size_t j = i + 1; j < fs.size() && !clash; ++j) clash = overlap(fs[i], fs[j], 0.02);
    if (clash) continue;
    place(table, tp, table_slots);
    for (const auto& p : chair_poses) place(chair, p, chair_slots);
    occupied.insert(occupied.end(), fs.begin(), fs.end());
    if (rng.chance(0.7))
      clutter_on(tp, tb.max().z(), Eigen::AlignedBox2d(tb.min().head<2>().cast<double>() * 0.7, tb.max().head<2>().cast<double>() * 0.7),
                 1 + rng.index(3));
    return;
  }
}

// How far from a rectangular table's long axis a chair facing it stands when pushed in until the
// first of its parts at the height of the table's top (its back posts or shell, or the armrests
// against an apron) presses 1 cm into the top's edge or the apron (GEO-3b).
double Builder::pushed_in_distance(const Model& table, const Model& chair) {
  constexpr double kPress = 0.01;
  const double edge = table.bounds().max().y();
  if (chair.name == "chair/arms-a" && table.name == "table/rect-a") return 0.402 + 0.205 - kPress;  // armrests on the apron
  const double back_front = chair.name == "chair/armless-b" ? 0.213 : 0.162;  // the back's table-facing side, chair frame −y
  return edge - back_front - kPress;
}

// The chair at table-local x on `side`, facing the table square (a push straightens it), at
// `distance` from the table's long axis.
void Builder::push_in(Eigen::Isometry3d& chair_pose, const Eigen::Isometry3d& table_pose, double x, double side, double distance) {
  chair_pose = table_pose * pose_of((side > 0 ? kPi : 0.0) + pushes->uniform(-0.03, 0.03), Eigen::Vector3d(x, side * distance, 0));
}

void Builder::desk_group() {
  static const char* desks[] = {"pedestal-a", "frame-a"};
  const Model desk = make_desk(desks[rng.index(2)]);
  const Model chair = make_office_chair(rng.chance(0.5) ? "star-a" : "star-arms-a");
  const Model monitor = make_monitor(rng.chance(0.6) ? "flat-a" : "flat-wide-b");
  const Model keyboard = make_keyboard();
  const std::vector<int> desk_slots = {material(wood(rng)), material(rng.chance(0.5) ? wood(rng) : plastic(rng)), material(metal(rng))};
  const std::vector<int> chair_slots = {material(plain(rgb(34, 34, 36))), material(fabric(rng)), material(metal(rng))};
  const std::vector<int> monitor_slots = {material(plain(rgb(28, 28, 30))), material({rgb(14, 16, 22), Pattern::screen, 0.05f, 0.1f})};
  const std::vector<int> keyboard_slots = {material({rng.chance(0.7) ? rgb(40, 40, 42) : rgb(220, 220, 216), Pattern::keys, 0.1f, 0.019f})};
  const int count = rng.chance(0.4) ? 2 : 1;
  const Eigen::AlignedBox3f db = desk.bounds();
  const double top = db.max().z();
  for (int d = 0; d < count; ++d) {
    const auto pose = place_against_wall(desk);
    if (!pose) return;
    const std::size_t desk_footprint = occupied.size() - 1;
    place(desk, *pose, desk_slots);
    const bool two = db.sizes().x() > 1.3f && rng.chance(0.3);
    for (int i = 0; i < (two ? 2 : 1); ++i) {
      const double x = two ? (i == 0 ? -0.3 : 0.3) : rng.uniform(-0.15, 0.15);
      const double yaw = two ? (i == 0 ? 0.2 : -0.2) : rng.uniform(-0.15, 0.15);
      place(monitor, *pose * pose_of(yaw, Eigen::Vector3d(x, db.min().y() + 0.14, top - 0.002)), monitor_slots);
    }
    place(keyboard, *pose * pose_of(rng.uniform(-0.08, 0.08), Eigen::Vector3d(rng.uniform(-0.1, 0.1), 0.06, top - 0.002)), keyboard_slots);
    clutter_on(*pose, top, Eigen::AlignedBox2d(Vector2d(db.min().x() + 0.08, 0.0), Vector2d(db.max().x() - 0.08, db.max().y() - 0.06)),
               1 + rng.index(3));
    // The office chair in front, turned a little, its seat perhaps under the desk.
    for (int attempt = 0; attempt < 10; ++attempt) {
      const Eigen::Isometry3d cp =
          *pose * pose_of(kPi + rng.uniform(-0.7, 0.7), Eigen::Vector3d(rng.uniform(-0.25, 0.25), db.max().y() + rng.uniform(0.1, 0.45), 0));
      const Footprint f = footprint(chair, cp);
      if (!free({f}, 0.03, desk_footprint)) continue;
      place(chair, cp, chair_slots);
      occupied.push_back(f);
      break;
    }
    if (rng.chance(0.6)) {
      const Model bin = make_trash_can();
      const Eigen::Isometry3d bp = *pose * pose_of(0, Eigen::Vector3d((rng.chance(0.5) ? -1 : 1) * (db.max().x() + 0.2), db.min().y() + 0.18, 0));
      if (free({footprint(bin, bp)}, 0.03)) {
        place(bin, bp, {material(plastic(rng))});
        occupied.push_back(footprint(bin, bp));
      }
    }
  }
}

// Up to `count` small objects (cups, books, a desk lamp, a small plant) on a surface at height
// `top`, inside `area` of the surface's frame, not on one another.
void Builder::clutter_on(const Eigen::Isometry3d& surface, double top, const Eigen::AlignedBox2d& area, int count) {
  std::vector<Footprint> here;
  for (int n = 0, tries = 0; n < count && tries < 30; ++tries) {
    const int kind = rng.index(10);
    Model m = kind < 4 ? make_cup(rng.chance(0.5) ? "mug-a" : "mug-b")
              : kind < 7 ? make_book(rng.chance(0.5) ? "hardcover-a" : "paperback-b")
              : kind < 9 ? make_lamp("desk-a")
                         : make_plant("potted-c");
    const Eigen::Isometry3d local = pose_of(rng.uniform(-kPi, kPi), Eigen::Vector3d(rng.uniform(area.min().x(), area.max().x()),
                                                                                  rng.uniform(area.min().y(), area.max().y()), 0));
    Footprint f = footprint(m, local);
    bool clash = false;
    for (const Footprint& o : here) clash |= overlap(f, o, 0.02);
    const Eigen::Vector2d e = f.half.cwiseAbs() * 1.42;
    if (clash || (f.c - e).x() < area.min().x() || (f.c + e).x() > area.max().x() || (f.c - e).y() < area.min().y() ||
        (f.c + e).y() > area.max().y())
      continue;
    here.push_back(f);
    ++n;
    Eigen::Isometry3d p = local;
    p.translation().z() = top - 0.002;
    std::vector<int> slots;
    if (m.category == "cup") slots = {material(plain(pick<5>(rng, {rgb(236, 236, 230), rgb(60, 90, 140), rgb(170, 50, 40), rgb(230, 200, 80), rgb(40, 40, 40)}), 0.02f))};
    else if (m.category == "book") slots = {material(plain(pick<6>(rng, {rgb(150, 40, 36), rgb(40, 60, 110), rgb(40, 90, 60), rgb(220, 210, 180), rgb(30, 30, 30), rgb(200, 120, 40)}), 0.05f))};
    else if (m.category == "lamp") slots = {material(metal(rng)), material(plastic(rng))};
    else slots = {material(plain(rgb(220, 220, 214))), material({rgb(60, 110, 50), Pattern::foliage, 0.25f, 0.02f}), material(plain(rgb(70, 50, 36), 0.1f))};
    place(m, surface * p, slots);
    if (m.category == "book" && rng.chance(0.4)) {  // a second book on the first
      Eigen::Isometry3d q = p * pose_of(rng.uniform(-0.3, 0.3), Eigen::Vector3d(0, 0, m.bounds().max().z() - 0.003));
      place(make_book("paperback-b"), surface * q, {material(plain(pick<4>(rng, {rgb(180, 60, 50), rgb(60, 80, 130), rgb(230, 225, 200), rgb(90, 120, 70)}), 0.05f))});
    }
  }
}

void Builder::sofa_group() {
  const Model sofa = make_sofa(rng.chance(0.5) ? "2-seat-a" : "3-seat-a");
  const auto pose = place_against_wall(sofa);
  if (!pose) return;
  const int cushion = material(fabric(rng));
  place(sofa, *pose, {cushion, material({L.materials[cushion].albedo * 0.93f, Pattern::fabric, 0.06f, 0.01f}), material(wood(rng))});
  const Eigen::AlignedBox3f sb = sofa.bounds();
  const Model pillow = make_pillow();
  const int pillow_mat = material(fabric(rng));
  const int pillows = rng.index(3) + (sofa.name == "sofa/3-seat-a" ? 1 : 0);
  for (int i = 0; i < pillows; ++i) {
    const double x = (i == 0 ? -1 : 1) * (0.5 * sb.sizes().x() - 0.4) + (i == 2 ? -(0.5 * sb.sizes().x() - 0.4) : 0.0);
    Eigen::Isometry3d p = *pose * pose_of(rng.uniform(-0.3, 0.3), Eigen::Vector3d(x, -0.2, 0.44));
    p.rotate(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()));
    place(pillow, p, {pillow_mat});
  }
  if (rng.chance(0.8)) {
    const Model ct = make_coffee_table("low-a");
    const Eigen::Isometry3d cp = *pose * pose_of(rng.uniform(-0.08, 0.08), Eigen::Vector3d(rng.uniform(-0.1, 0.1), sb.max().y() + 0.6, 0));
    if (free({footprint(ct, cp)})) {
      place(ct, cp, {material(wood(rng))});
      occupied.push_back(footprint(ct, cp));
      if (rng.chance(0.6)) clutter_on(cp, ct.bounds().max().z(), Eigen::AlignedBox2d(Vector2d(-0.4, -0.2), Vector2d(0.4, 0.2)), 1 + rng.index(2));
    }
  }
  if (rng.chance(0.6)) {
    const Model lamp = make_lamp("floor-a");
    const Eigen::Isometry3d lp = *pose * pose_of(0, Eigen::Vector3d((rng.chance(0.5) ? -1 : 1) * (0.5 * sb.sizes().x() + 0.3), sb.min().y() + 0.25, 0));
    if (free({footprint(lamp, lp)}, 0.03)) {
      place(lamp, lp, {material(metal(rng)), material(plain(pick<3>(rng, {rgb(236, 228, 210), rgb(220, 220, 220), rgb(200, 180, 150)}), 0.03f))});
      occupied.push_back(footprint(lamp, lp));
    }
  }
  if (rng.chance(0.7)) {
    const Model picture = make_picture("framed-a");
    // Above the sofa: on the same wall as its back.
    const Eigen::Vector3d back = *pose * Eigen::Vector3d(0, sb.min().y(), 0);
    for (int k = 0; k < 4; ++k) {
      const Vector2d on = wall_point(k, k % 2 == 0 ? back.x() : back.y());
      if ((on - back.head<2>()).norm() > 0.1) continue;
      const double s = k % 2 == 0 ? back.x() : back.y(), z = rng.uniform(1.35, 1.6);
      if (!wall_span_free(k, s - 0.4, s + 0.4, z - 0.28, z + 0.28)) break;
      wall_items.push_back({k, s - 0.4, s + 0.4, z - 0.28, z + 0.28});
      place(picture, pose_of(wall_yaw(k), Eigen::Vector3d(on.x(), on.y(), z)),
            {material(wood(rng)), material({rgb(120, 130, 110), Pattern::painting, 0.5f, 0.08f})});
      break;
    }
  }
}

void Builder::fill_compartment(const Eigen::Isometry3d& shelf, const Eigen::AlignedBox3f& c) {
  const int id = new_instance("books", "books/row-" + std::to_string(++book_rows), shelf);
  const double width = c.sizes().x(), clear = c.sizes().z(), depth = c.sizes().y();
  const double fill = rng.uniform(0.3, 0.95) * width;
  double x = c.min().x() + (rng.chance(0.5) ? 0.0 : rng.uniform(0.0, width - fill));
  const double end = x + fill;
  static const std::array<Eigen::Vector3f, 8> covers = {rgb(150, 40, 36), rgb(40, 60, 110), rgb(40, 90, 60), rgb(220, 210, 180),
                                                        rgb(30, 30, 30), rgb(200, 120, 40), rgb(110, 40, 80), rgb(230, 230, 226)};
  while (true) {
    const double bw = rng.uniform(0.015, 0.045);
    if (x + bw > end) break;
    const double bh = std::min(clear - 0.012, clear * rng.uniform(0.55, 0.95)), bd = depth * rng.uniform(0.6, 0.9);
    Primitive p = box(V(static_cast<float>(x + 0.5 * bw), c.min().y() + static_cast<float>(0.5 * bd) + 0.004f, c.min().z() + static_cast<float>(0.5 * bh) - 0.003f),
                      V(static_cast<float>(0.5 * bw), static_cast<float>(0.5 * bd), static_cast<float>(0.5 * bh)), 0.002f, 0);
    transform(p, shelf.linear().cast<float>(), shelf.translation().cast<float>(), id,
              {material(plain(pick<8>(rng, covers), 0.04f))});
    L.sdf.add_solid(p);
    L.instances[id].bounds.extend(L.sdf.solids.back().bounds.cast<double>());
    x += bw + rng.uniform(0.0, 0.003);
  }
  L.surface_area += 2 * fill * clear * 0.8;
  if (L.instances[id].bounds.isEmpty()) L.instances.pop_back();
}

void Builder::shelves() {
  const std::string variant = rng.chance(0.5) ? "tall-a" : "wide-b";
  const Model shelf = make_bookshelf(variant);
  const std::vector<int> slots = {material(rng.chance(0.6) ? wood(rng) : plain(rgb(236, 236, 232), 0.02f))};
  const int count = rng.chance(0.5) ? 2 : 1;
  std::optional<Eigen::Isometry3d> first;
  for (int i = 0; i < count; ++i) {
    std::optional<Eigen::Isometry3d> pose;
    if (first) {  // the same model beside the first one
      const Eigen::Isometry3d p = *first * pose_of(0, Eigen::Vector3d(shelf.bounds().sizes().x() + 0.01, 0, 0));
      const Footprint f = footprint(shelf, p);
      if (free({f}, 0.005)) {
        occupied.push_back(f);
        pose = p;
      }
    } else {
      pose = place_against_wall(shelf);
    }
    if (!pose) return;
    if (!first) first = pose;
    place(shelf, *pose, slots);
    for (const auto& c : bookshelf_compartments(variant))
      if (rng.chance(0.85)) fill_compartment(*pose, c);
  }
}

void Builder::cabinets() {
  const int count = 1 + (rng.chance(0.4) ? 1 : 0);
  for (int i = 0; i < count; ++i) {
    const Model cab = make_cabinet(rng.chance(0.5) ? "2-door-a" : "drawers-a");
    const auto pose = place_against_wall(cab);
    if (!pose) continue;
    const int body = material(rng.chance(0.5) ? wood(rng) : plain(pick<3>(rng, {rgb(230, 230, 226), rgb(120, 124, 128), rgb(200, 190, 170)}), 0.02f));
    place(cab, *pose, {body, material(metal(rng)), body});
    const Eigen::AlignedBox3f b = cab.bounds();
    if (rng.chance(0.6))
      clutter_on(*pose, b.max().z(), Eigen::AlignedBox2d(Vector2d(b.min().x() + 0.1, b.min().y() + 0.1), Vector2d(b.max().x() - 0.1, b.max().y() - 0.1)),
                 1 + rng.index(2));
  }
}

void Builder::small_things() {
  // Plants (sometimes the same model twice), boxes (some stacked), a spare chair of another variant.
  const std::string plant_variant = rng.chance(0.5) ? "potted-a" : "potted-b";
  const std::vector<int> plant_slots = {material(plain(pick<3>(rng, {rgb(168, 92, 62), rgb(226, 224, 218), rgb(60, 60, 64)}), 0.04f)),
                                        material({rgb(58, 104, 46), Pattern::foliage, 0.28f, 0.025f}), material(plain(rgb(66, 48, 34), 0.12f))};
  for (int i = 0, n = 1 + rng.index(3); i < n; ++i) {
    const Model plant = make_plant(i == 2 ? (plant_variant == "potted-a" ? "potted-b" : "potted-a") : plant_variant);
    if (const auto pose = place_against_wall(plant)) place(plant, *pose * pose_of(rng.uniform(-kPi, kPi), Eigen::Vector3d(0, 0, 0)), plant_slots);
  }
  static const char* boxes[] = {"cardboard-a", "cardboard-b", "cardboard-c"};
  for (int i = 0, n = rng.index(4); i < n; ++i) {
    const Model b = make_box(boxes[rng.index(3)]);
    const auto pose = place_against_wall(b);
    if (!pose) continue;
    const int cardboard = material({pick<2>(rng, {rgb(160, 122, 80), rgb(176, 140, 96)}), Pattern::plain, 0.06f, 0.05f});
    const Eigen::Isometry3d p = *pose * pose_of(rng.uniform(-0.1, 0.1), Eigen::Vector3d::Zero());
    place(b, p, {cardboard});
    if (rng.chance(0.4)) {
      const Model top = make_box("cardboard-c");
      place(top, p * pose_of(rng.uniform(-0.4, 0.4), Eigen::Vector3d(0, 0, b.bounds().max().z() - 0.003)), {cardboard});
    }
  }
  if (rng.chance(0.7)) {
    const Model chair = make_chair(rng.chance(0.5) ? "arms-a" : "armless-b");
    if (const auto pose = place_against_wall(chair))
      place(chair, *pose * pose_of(rng.uniform(-0.3, 0.3), Eigen::Vector3d(0, 0.05, 0)),
            {material(chair.name == "chair/armless-b" ? metal(rng) : wood(rng)), material(chair.name == "chair/armless-b" ? plastic(rng) : fabric(rng))});
  }
  if (rng.chance(0.35)) {
    const Model board = make_whiteboard();
    if (const auto pose = hang_on_wall(board, 1.45)) place(board, *pose, {material(plain(rgb(244, 244, 242), 0.01f)), material(metal(rng))});
  }
  for (int i = 0, n = rng.index(3); i < n; ++i) {
    const Model picture = make_picture(rng.chance(0.5) ? "framed-a" : "framed-b");
    if (const auto pose = hang_on_wall(picture, rng.uniform(1.4, 1.7)))
      place(picture, *pose, {material(rng.chance(0.5) ? wood(rng) : plain(rgb(30, 30, 30))),
                             material({pick<3>(rng, {rgb(120, 130, 110), rgb(150, 110, 90), rgb(90, 110, 150)}), Pattern::painting, 0.5f, 0.08f})});
  }
}

void Builder::furnish() {
  // Large groups first, in a random order, then the small things that fill the gaps.
  std::vector<std::function<void()>> groups;
  if (rng.chance(0.9)) groups.emplace_back([this] { table_group(); });
  if (rng.chance(0.8)) groups.emplace_back([this] { desk_group(); });
  if (W * D > 18 && rng.chance(0.7)) groups.emplace_back([this] { sofa_group(); });
  if (rng.chance(0.85)) groups.emplace_back([this] { shelves(); });
  if (rng.chance(0.7)) groups.emplace_back([this] { cabinets(); });
  for (std::size_t i = groups.size(); i > 1; --i) std::swap(groups[i - 1], groups[static_cast<std::size_t>(rng.index(static_cast<int>(i)))]);
  for (auto& g : groups) g();
  // Rooms as scanned are rarely sparse: add desks, shelves or cabinets while the furniture covers
  // less than a fifth of the floor (footprints after the door's swing area).
  auto covered = [this] {
    double a = 0;
    for (std::size_t i = 1; i < occupied.size(); ++i) a += 4 * occupied[i].half.x() * occupied[i].half.y();
    return a / (W * D);
  };
  for (int round = 0; round < 4 && covered() < 0.2; ++round) {
    switch (rng.index(3)) {
      case 0: desk_group(); break;
      case 1: shelves(); break;
      default: cabinets(); break;
    }
  }
  small_things();
}

}  // namespace sm::algo::scene::layout
