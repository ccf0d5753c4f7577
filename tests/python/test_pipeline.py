"""The long commands as functions: keyword arguments named like the CLI's flags, the same results
as the CLI, progress through a callback that another Python thread can watch."""

import json
import shutil
import threading
import time

import numpy as np
import pytest

import scenemark


def test_import_mesh_makes_the_document_the_cli_makes(cli, room, tmp_path):
    cli.run("export", "ply", room / "scene.smk", "-o", tmp_path / "room.ply")
    stages = []
    r = scenemark.import_mesh(tmp_path / "room.ply", output=tmp_path / "py.smk", author="ann",
                              progress=lambda *a: stages.append(a))
    cli.run("--author", "ann", "import", tmp_path / "room.ply", "-o", tmp_path / "cli.smk")
    a, b = scenemark.open(tmp_path / "py.smk"), scenemark.open(tmp_path / "cli.smk")
    assert a.content_hash == b.content_hash
    assert [(c.title, c.author, c.ops) for c in a.history] == [(c.title, c.author, c.ops) for c in b.history]
    assert r["title"] == a.history[0].title
    assert stages == [("reading", 0, 1), ("reading", 1, 1), ("writing", 0, 1), ("writing", 1, 1)]
    with pytest.raises(scenemark.InvalidInputError):
        scenemark.import_mesh(tmp_path / "room.ply", output=tmp_path / "py.smk")
    scenemark.import_mesh(tmp_path / "room.ply", output=tmp_path / "py.smk", force=True)


def test_segment_takes_the_cli_flags_and_gives_its_result(cli, room, tmp_path):
    a, b = tmp_path / "a.smk", tmp_path / "b.smk"
    shutil.copyfile(room / "scene.smk", a)
    shutil.copyfile(room / "scene.smk", b)
    r = scenemark.segment(a, mode="paper", k=400, min_size=30, gamma=0.6)
    line = cli.run("segment", b, "--mode", "paper", "--k", 400, "--min-size", 30, "--gamma", 0.6).stdout.strip()
    assert line == f"{r['supervertices']} supervertices, {r['regions']} regions"
    da, db = scenemark.open(a), scenemark.open(b)
    np.testing.assert_array_equal(da.supervertex, db.supervertex)
    assert [c.title for c in da.history] == [c.title for c in db.history]
    assert da.history[-1].title == "Segment (paper)"


def test_the_gil_is_released_while_segment_works(room, tmp_path):
    path = tmp_path / "doc.smk"
    shutil.copyfile(room / "scene.smk", path)
    ticks, running = [], threading.Event()

    def watch():
        running.set()
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    done = threading.Event()
    watcher = threading.Thread(target=watch)
    seen = []

    def progress(stage, i, n):
        seen.append((stage, i, n, len(ticks)))

    watcher.start()
    running.wait()
    scenemark.segment(path, progress=progress)
    done.set()
    watcher.join()
    # The watcher ran while segment computed: ticks between the start and end callbacks.
    assert seen[0][:3] == ("segmenting", 0, 1) and seen[-1][:3] == ("segmenting", 1, 1)
    assert seen[-1][3] - seen[0][3] >= 3, seen


def test_project_reports_each_frame_to_the_callback(cli, copy_of):
    path = copy_of("ground_truth.smk")
    calls = []
    r = scenemark.project(path, depth_test=True, progress=lambda stage, i, n: calls.append((stage, i, n,
                                                                                          threading.get_ident())))
    assert r["frames"] == 4 and r["said"] == "4 frame masks"
    assert sorted(i for _, i, _, _ in calls) == [1, 2, 3, 4] and {n for _, _, n, _ in calls} == {4}
    doc = scenemark.open(path)
    assert doc.history[-1].title == "Project regions into frames"
    assert all(f.has_mask for f in doc.frames)


def test_an_exception_in_the_callback_stops_project_and_records_nothing(copy_of):
    path = copy_of("ground_truth.smk")
    before = len(scenemark.open(path).history)

    def stop(stage, i, n):
        raise KeyboardInterrupt("enough")

    with pytest.raises(KeyboardInterrupt, match="enough"):
        scenemark.project(path, progress=stop)
    assert len(scenemark.open(path).history) == before


def test_export_scannet_writes_what_the_cli_writes(cli, room, tmp_path):
    r = scenemark.export_scannet(room / "ground_truth.smk", output=tmp_path / "py", scene="room")
    cli.run("export", "scannet", room / "ground_truth.smk", "-o", tmp_path / "cli", "--scene", "room")
    for name in ("room.aggregation.json", "room_vh_clean_2.0.010000.segs.json"):
        assert json.load(open(tmp_path / "py" / name)) == json.load(open(tmp_path / "cli" / name))
    assert (tmp_path / "py" / "room_vh_clean_2.ply").read_bytes() == (tmp_path / "cli" / "room_vh_clean_2.ply").read_bytes()
    assert r["groups"] == len(json.load(open(tmp_path / "py" / "room.aggregation.json"))["segGroups"])


def test_import_scannet_reads_the_exported_scan_back(room, tmp_path):
    scenemark.export_scannet(room / "ground_truth.smk", output=tmp_path / "scan", scene="room")
    scenemark.import_scannet(tmp_path / "scan", output=tmp_path / "back.smk")
    a, b = scenemark.open(room / "ground_truth.smk"), scenemark.open(tmp_path / "back.smk")
    np.testing.assert_array_equal(a.positions, b.positions)
    names = lambda d: [d.labels[i].name if i >= 0 else None for i in d.label]
    assert names(a) == names(b)


def test_evaluate_oce_gives_the_cli_figures(cli, room, segmented):
    for level in ("region", "supervertex"):
        r = scenemark.evaluate_oce(segmented, truth=room / "ground_truth.smk", level=level, boundary_tolerance=1)
        c = cli.json("eval", "oce", segmented, "--truth", room / "ground_truth.smk", "--level", level,
                     "--boundary-tolerance", 1, "--json")
        assert r.keys() == c.keys()
        for key in c:
            assert r[key] == pytest.approx(c[key], abs=1e-6)
    same = scenemark.evaluate_oce(room / "ground_truth.smk", truth=room / "ground_truth.smk")
    assert same["oce"] == 0


def test_to_open3d_when_open3d_is_installed(room):
    open3d = pytest.importorskip("open3d")
    doc = scenemark.open(room / "ground_truth.smk")
    mesh = doc.to_open3d(color_by="label")
    assert isinstance(mesh, open3d.geometry.TriangleMesh)
    np.testing.assert_allclose(np.asarray(mesh.vertices), doc.positions)
    np.testing.assert_array_equal(np.asarray(mesh.triangles), doc.faces)
    np.testing.assert_allclose(np.asarray(mesh.vertex_colors) * 255, doc.vertex_colors("label"), atol=1e-3)
