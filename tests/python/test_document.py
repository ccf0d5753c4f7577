"""scenemark.open: arrays over the document's memory that equal what `scenemark export` writes,
and tables that equal what the CLI lists."""

import gc
import json

import numpy as np
import pytest

import scenemark
from ply import read_ply


def test_mesh_arrays_equal_the_exported_ply(cli, room, tmp_path):
    doc = scenemark.open(room / "ground_truth.smk")
    cli.run("export", "ply", room / "ground_truth.smk", "--color-by", "rgb", "-o", tmp_path / "rgb.ply")
    ply = read_ply(tmp_path / "rgb.ply")
    v = ply["vertex"]
    assert doc.positions.shape == (doc.vertex_count, 3) and doc.positions.dtype == np.float32
    assert doc.faces.shape == (doc.face_count, 3) and doc.faces.dtype == np.uint32
    assert doc.colors.shape == (doc.vertex_count, 3) and doc.colors.dtype == np.uint8
    np.testing.assert_array_equal(doc.positions, np.stack([v["x"], v["y"], v["z"]], axis=1))
    np.testing.assert_array_equal(doc.colors, np.stack([v["red"], v["green"], v["blue"]], axis=1))
    np.testing.assert_array_equal(doc.faces, ply["face"])


@pytest.mark.parametrize("level", ["supervertex", "region", "label"])
def test_vertex_colors_equal_export_ply_color_by(cli, room, tmp_path, level):
    doc = scenemark.open(room / "ground_truth.smk")
    cli.run("export", "ply", room / "ground_truth.smk", "--color-by", level, "-o", tmp_path / "c.ply")
    v = read_ply(tmp_path / "c.ply")["vertex"]
    np.testing.assert_array_equal(doc.vertex_colors(level), np.stack([v["red"], v["green"], v["blue"]], axis=1))


def test_hierarchy_arrays_equal_the_exported_scannet_files(cli, room, tmp_path):
    doc = scenemark.open(room / "ground_truth.smk")
    cli.run("export", "scannet", room / "ground_truth.smk", "--scene", "room", "-o", tmp_path / "scan")
    segs = json.load(open(tmp_path / "scan" / "room_vh_clean_2.0.010000.segs.json"))
    seg_indices = np.array(segs["segIndices"])
    sv = doc.supervertex
    assert sv.shape == (doc.vertex_count,) and sv.dtype == np.uint32
    # IO-21: a supervertex's segment id is its smallest vertex.
    smallest = np.full(doc.supervertex_count, doc.vertex_count, dtype=np.int64)
    np.minimum.at(smallest, sv, np.arange(doc.vertex_count))
    np.testing.assert_array_equal(seg_indices, smallest[sv])

    groups = json.load(open(tmp_path / "scan" / "room.aggregation.json"))["segGroups"]
    group_of_segment = {s: g for g in groups for s in g["segments"]}
    names = [l.name for l in doc.labels]
    seen_regions = set()
    for g in groups:
        members = np.isin(seg_indices, g["segments"])
        regions = np.unique(doc.region[members])
        assert len(regions) == 1, "a segGroup is one region"
        assert regions[0] not in seen_regions
        seen_regions.add(regions[0])
        assert {names[i] for i in np.unique(doc.label[members])} == {g["label"]}
    unlabelled = doc.label == -1
    assert not any(int(s) in group_of_segment for s in np.unique(seg_indices[unlabelled]))


def test_arrays_are_read_only_views_that_outlive_the_document(room):
    doc = scenemark.open(room / "ground_truth.smk")
    positions, faces, sv = doc.positions, doc.faces, doc.supervertex
    for a in (positions, faces, doc.colors, sv, doc.region, doc.label):
        assert not a.flags.writeable and not a.flags.owndata and a.base is not None
        with pytest.raises(ValueError):
            a[0] = 0
    # The same memory each time: views, not copies.
    assert np.shares_memory(doc.positions, positions) and np.shares_memory(doc.supervertex, sv)
    expected = positions.copy()
    doc.close()
    del doc
    gc.collect()
    np.testing.assert_array_equal(positions, expected)
    assert int(faces.max()) < len(positions)


def test_tables_equal_what_the_cli_lists(cli, room):
    path = room / "ground_truth.smk"
    doc = scenemark.open(path)
    regions = cli.json("regions", path, "--json")
    assert [r.hex for r in doc.regions] == [r["id"] for r in regions]
    assert [r.vertices for r in doc.regions] == [r["vertices"] for r in regions]
    assert [r.label or "" for r in doc.regions] == [r.get("label") or "" for r in regions]
    assert [r.index for r in doc.regions] == list(range(len(regions)))
    labels = cli.json("labels", "list", path, "--json")
    assert [(l.hex, l.name, l.nyu40, l.scannet) for l in doc.labels] == [
        (l["id"], l["name"], l.get("nyu40"), l.get("scannet")) for l in labels]
    log = cli.json("log", path, "--json")
    assert [(c.id, c.title, c.author, c.time_ms, c.ops) for c in doc.history] == [
        (c["id"], c["title"], c["author"], c["time_ms"], c["ops"]) for c in log]
    info = cli.json("info", path, "--json")
    assert doc.content_hash == info["content_hash"]
    assert len(doc.frames) == info["frames"] == 4


def test_region_and_label_index_the_tables(room):
    doc = scenemark.open(room / "ground_truth.smk")
    counts = np.bincount(doc.region, minlength=len(doc.regions))
    assert list(counts) == [r.vertices for r in doc.regions]
    for r in doc.regions:
        members = doc.region == r.index
        expected = -1 if r.label_index is None else r.label_index
        assert (doc.label[members] == expected).all()
        assert r.label == (None if r.label_index is None else doc.labels[r.label_index].name)


def test_frames_give_cameras_and_masks(cli, copy_of):
    path = copy_of("ground_truth.smk")
    doc = scenemark.open(path)
    f = doc.frames[0]
    assert f.intrinsics.width == 160 and f.intrinsics.height == 120
    assert f.intrinsics.matrix.shape == (3, 3) and f.intrinsics.matrix[0, 0] == f.intrinsics.fx
    assert f.pose.shape == (4, 4) and np.allclose(f.pose[3], [0, 0, 0, 1])
    assert np.allclose(f.pose[:3, :3] @ f.pose[:3, :3].T, np.eye(3), atol=1e-6)
    assert f.color_path.endswith(f.color_image) and not f.has_mask and doc.mask(0) is None
    cli.run("project", path)
    doc = scenemark.open(path)
    mask = doc.mask(0)
    assert mask.shape == (120, 160) and mask.dtype == np.int32
    assert mask.min() >= -1 and mask.max() < len(doc.regions) and (mask >= 0).mean() > 0.5
    with pytest.raises(scenemark.InvalidInputError, match="frame 9 of 4"):
        doc.mask(9)


def test_metadata_and_unsegmented_documents(room):
    doc = scenemark.open(room / "scene.smk")
    assert not doc.is_segmented and doc.supervertex is None and doc.regions == []
    assert (doc.region == -1).all() and (doc.label == -1).all()
    assert isinstance(doc.metadata, dict) and doc.metadata
