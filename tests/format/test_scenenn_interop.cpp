// SceneNN import and export (spec/interop.md, IO-40 …).
#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <fstream>

#include "format/image_io.hpp"
#include "format/label_png.hpp"
#include "format/labelled_ply.hpp"
#include "format/scenenn_interop.hpp"
#include "format/trajectory.hpp"
#include "ops/generate.hpp"
#include "tests/support/document_shape.hpp"
#include "tests/support/result_text.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

using namespace sm;

namespace {

model::Document document_of(format::ScenennImport scene) {
  ops::History h{model::Document(scene.mesh)};
  auto done = h.edit(testing::meta("import"), [&](ops::ChangeBuilder& b) { return format::record_annotation(b, std::move(scene.annotation)); });
  REQUIRE_MESSAGE(done, testing::error_text(done));
  return h.current();
}

bool any_contains(const std::vector<std::string>& lines, const std::string& a, const std::string& b = "") {
  for (const auto& l : lines)
    if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) return true;
  return false;
}

// A 4 × 4 grid whose rows carry the annotation ids `row_ids`.
void write_scene(const std::filesystem::path& dir, const std::array<std::uint32_t, 4>& row_ids, const std::string& xml) {
  std::filesystem::create_directories(dir);
  std::vector<std::uint32_t> labels;
  for (const auto id : row_ids) labels.insert(labels.end(), 4, id);
  std::vector<model::Rgb8> colors(16, model::Rgb8{9, 9, 9});
  format::LabelledPlyOptions o;
  o.label_type = format::PlyLabelType::uint32;
  REQUIRE(format::write_labelled_ply(dir / "061.ply", *testing::grid_mesh(4, 4), colors, labels, o).ok());
  std::ofstream(dir / "061.xml") << xml;
}

}  // namespace

TEST_CASE("IO-40: a generated ground truth exported to SceneNN and imported again keeps partition, labels, cameras and masks") {
  ops::GenerateRequest request;
  request.scene.seed = 21;
  request.scene.target_vertices = 15000;
  request.frames.count = 2;
  request.frames.width = 64;
  request.frames.height = 48;
  auto scene = ops::generate(request);
  REQUIRE(scene);
  auto history = ops::ground_truth_document(*scene, request);
  // A mask on the second frame: left half one object, right half void.
  const auto& frame = history.current().frames()[1];
  const auto object = history.current().region_ids_sorted().front();
  std::vector<model::RegionId> pixels(64 * 48, model::RegionId::none);
  for (std::size_t p = 0; p < pixels.size(); ++p)
    if (p % 64 < 32) pixels[p] = object;
  REQUIRE(history.edit(testing::meta("mask"), [&](ops::ChangeBuilder& b) { return b.set_mask(frame.id, *model::Mask::from_pixels(64, 48, pixels)); }));
  const auto truth = history.current();
  testing::TempDir dir;
  auto exported = format::write_scenenn_scene(dir.path() / "nn", truth, {"061", false});
  REQUIRE_MESSAGE(exported, testing::error_text(exported));
  CHECK(exported->objects == truth.region_count());
  CHECK(exported->frames == 2);
  CHECK(exported->masks == 1);
  auto without_camera = format::read_scenenn_scene(dir.path() / "nn", nullptr);
  REQUIRE(without_camera);
  CHECK(any_contains(without_camera->warnings, "trajectory.log: not read into frames"));
  auto back = format::read_scenenn_scene(dir.path() / "nn", nullptr, truth.frames().front().intrinsics);
  REQUIRE_MESSAGE(back, testing::error_text(back));
  CHECK(back->warnings.empty());
  // SceneNN has one supervertex per object (IO-41): the ground truth has exactly that.
  CHECK(testing::shape_of(document_of(std::move(*back))) == testing::shape_of(truth));
}

TEST_CASE("IO-42: <label> elements give the label (text, else nyu_class) and its NYU40 class, SceneNN's variants are read and reported") {
  testing::TempDir dir;
  write_scene(dir.path(), {0, 3, 7, 9}, R"(<annotation>
  <label id="3" nyu_class="chair" text="desk chair" aabbox="0 0 0 1 1 1" obbox="0 0 0 1 1 1 0 0 0 1"/>
  <label id="7" nyu_class="prop" text="" />
  <label id="9" nyu_class="" text="" />
  <label id="12" nyu_class="lamp" text="lamp" />
</annotation>)");
  auto imported = format::read_scenenn_scene(dir.path(), nullptr);
  REQUIRE_MESSAGE(imported, testing::error_text(imported));
  const auto& w = imported->warnings;
  CHECK(any_contains(w, "061.xml: line 3", "nyu_class 'prop' read as the NYU40 class 'otherprop'"));
  CHECK(any_contains(w, "061.xml: line 4", "neither text nor nyu_class"));
  CHECK(any_contains(w, "<label id=\"12\">", "has no vertex"));
  const auto doc = document_of(std::move(*imported));
  CHECK(doc.supervertex_count() == 4);
  CHECK(doc.region_count() == 4);
  const auto name_at = [&](model::VertexIndex v) {
    const auto* l = doc.label(doc.region(doc.region_of_vertex(v))->annotation.label);
    return l ? l->name : std::string();
  };
  CHECK(name_at(0).empty());  // id 0: unannotated
  CHECK(name_at(4) == "desk chair");
  CHECK(doc.label_by_name("desk chair")->nyu40_id == 5);
  CHECK(name_at(8) == "prop");
  CHECK(doc.label_by_name("prop")->nyu40_id == 40);
  CHECK(name_at(12).empty());
}

TEST_CASE("IO-42: a vertex label without a <label> element is unlabelled and reported, a repeated id is reported") {
  testing::TempDir dir;
  write_scene(dir.path(), {1, 1, 2, 5}, R"(<annotation><label id="1" text="bed"/><label id="1" text="sofa"/></annotation>)");
  auto imported = format::read_scenenn_scene(dir.path(), nullptr);
  REQUIRE(imported);
  CHECK(any_contains(imported->warnings, "vertex label 2 has no <label>"));
  CHECK(any_contains(imported->warnings, "repeats the id of line 1"));
  const auto doc = document_of(std::move(*imported));
  CHECK(doc.label_by_name("sofa"));
  CHECK_FALSE(doc.label_by_name("bed"));
}

TEST_CASE("IO-46: malformed XML and a <label> without a valid id are errors naming the line") {
  auto broken = format::parse_scenenn_xml("<annotation>\n<label id=\"1\" text=\"x\">\n</annotation>", "061.xml");
  REQUIRE_FALSE(broken);
  CHECK(broken.error().code == ErrorCode::corrupt_data);
  CHECK_MESSAGE(broken.error().what().find("061.xml: line 3") != std::string::npos, broken.error().what());
  auto bad_id = format::parse_scenenn_xml("<annotation>\n<label id=\"-2\"/>\n</annotation>", "061.xml");
  REQUIRE_FALSE(bad_id);
  CHECK(bad_id.error().what().find("061.xml: line 2") != std::string::npos);
  CHECK_FALSE(format::parse_scenenn_xml("<annotation><label text=\"no id\"/></annotation>", "061.xml"));
}

TEST_CASE("IO-44: the oriented box holds centre, dimensions and the rotation as a quaternion x y z w") {
  const Eigen::Quaterniond rotation(Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()));
  std::vector<Eigen::Vector3d> points;
  for (int x = 0; x <= 10; ++x)
    for (int y = 0; y <= 4; ++y)
      for (int z = 0; z <= 1; ++z) points.push_back(rotation * Eigen::Vector3d(0.4 * x - 2.0, 0.25 * y - 0.5, 0.2 * z - 0.1) + Eigen::Vector3d(1, 2, 3));
  const auto box = format::oriented_box(points);
  CHECK(box.centre.isApprox(Eigen::Vector3d(1, 2, 3), 1e-9));
  CHECK(box.dimensions.isApprox(Eigen::Vector3d(4.0, 1.0, 0.2), 1e-9));
  const Eigen::Quaterniond q(box.quaternion_xyzw[3], box.quaternion_xyzw[0], box.quaternion_xyzw[1], box.quaternion_xyzw[2]);
  // The box axes are the rotated x, y, z up to sign.
  const Eigen::Matrix3d axes = q.toRotationMatrix(), expected = rotation.toRotationMatrix();
  for (int c = 0; c < 3; ++c) CHECK(std::abs(axes.col(c).dot(expected.col(c))) == doctest::Approx(1.0));
}

TEST_CASE("IO-45: 2D labels pack the id into B G R A as OpenCV orders the channels") {
  testing::TempDir dir;
  const format::LabelImage image{2, 1, {0x01020304u, 0xA0B0C0D0u}};
  REQUIRE(format::write_packed_label_png(dir.path() / "l.png", image).ok());
  auto back = format::read_packed_label_png(dir.path() / "l.png");
  REQUIRE(back);
  CHECK(back->pixels == image.pixels);
  // Read as an ordinary colour image (RGB): R = c2, G = c1, B = c0.
  auto rgb = format::read_image(dir.path() / "l.png");
  REQUIRE(rgb);
  CHECK(rgb->at(0, 0)[0] == 0x03);
  CHECK(rgb->at(0, 0)[1] == 0x02);
  CHECK(rgb->at(0, 0)[2] == 0x01);
}

TEST_CASE("IO-40: vertex labels are read from ASCII PLY too, a bad value names the vertex and the line") {
  testing::TempDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty int label\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::ofstream(dir.path() / "a.ply") << header << "0 0 0 5\n1 0 0 5\n0 1 0 7\n3 0 1 2\n";
  auto labels = format::read_ply_vertex_labels(dir.path() / "a.ply");
  REQUIRE_MESSAGE(labels, testing::error_text(labels));
  CHECK(*labels == std::vector<std::uint32_t>{5, 5, 7});
  std::ofstream(dir.path() / "b.ply") << header << "0 0 0 5\n1 0 0 -1\n0 1 0 7\n3 0 1 2\n";
  auto bad = format::read_ply_vertex_labels(dir.path() / "b.ply");
  REQUIRE_FALSE(bad);
  CHECK_MESSAGE(bad.error().what().find("vertex 1 has the label -1") != std::string::npos, bad.error().what());
  CHECK(bad.error().what().find("body line 2") != std::string::npos);
  std::ofstream(dir.path() / "c.ply") << header << "0 0 0 5\n1 0 0\n";
  CHECK_FALSE(format::read_ply_vertex_labels(dir.path() / "c.ply"));
  CHECK_FALSE(format::read_ply_vertex_labels(dir.path() / "a.ply", "instance"));
}
