"""scenemark.edit: the CLI's editing verbs through the same commands and journal, so the same
edits from Python and from the CLI give the same history."""

import re
import shutil

import numpy as np
import pytest

import scenemark

HEX = re.compile(r"[0-9a-f]{16}")


def plan(doc):
    """Regions and strokes for a fixed sequence of edits, chosen on the unedited document."""
    regions = sorted(doc.regions, key=lambda r: -r.vertices)
    big = regions[0]
    sv = doc.supervertex
    members = np.unique(sv[doc.region == big.index])
    first_vertex = lambda s: int(np.flatnonzero(sv == s)[0])
    return {
        "merge": [regions[1].id, regions[2].id],
        "label_vertex": first_vertex(members[0]),
        "extract": [int(members[0])],
        "split": (int(members[1]), int(members[-1])),
        "split_vertices": [first_vertex(members[1]), first_vertex(members[-1])],
    }


def cli_edits(cli, path, p):
    """The sequence as CLI commands; returns the lines each printed."""
    hexes = [f"{r:016x}" for r in p["merge"]]
    runs = [
        ("labels", "create", path, "thing", "--nyu40", 40),
        ("merge", path, *hexes),
        ("label", path, "thing", "--vertices", p["label_vertex"]),
        ("extract", path, "--supervertices", ",".join(map(str, p["extract"]))),
        ("split", path, "--vertices", ",".join(map(str, p["split_vertices"]))),
        ("undo", path),
        ("redo", path),
        ("label", path, "--clear", "--vertices", p["label_vertex"]),
    ]
    return [cli.run("--author", "ann", *args).stdout.strip() for args in runs]


def python_edits(path, p):
    with scenemark.edit(path, author="ann") as doc:
        outcomes = [
            doc.create_label("thing", nyu40=40),
            doc.merge(p["merge"]),
            doc.label("thing", vertices=[p["label_vertex"]]),
            doc.extract(p["extract"]),
            doc.split(vertices=p["split_vertices"]),
            doc.undo(),
            doc.redo(),
            doc.label(clear=True, vertices=[p["label_vertex"]]),
        ]
    return outcomes


def history(doc):
    return [(c.title, c.author, c.ops, c.undoes) for c in doc.history]


def partition(labels):
    """Vertex partition as canonical numbers: first appearance order."""
    _, first, inverse = np.unique(labels, return_index=True, return_inverse=True)
    order = np.argsort(np.argsort(first))
    return order[inverse]


def test_python_and_cli_edits_give_the_same_history(cli, segmented, tmp_path):
    a, b = tmp_path / "a.smk", tmp_path / "b.smk"
    shutil.copyfile(segmented, a)
    shutil.copyfile(segmented, b)
    p = plan(scenemark.open(a))
    said_cli = cli_edits(cli, a, p)
    outcomes = python_edits(b, p)
    da, db = scenemark.open(a), scenemark.open(b)
    assert history(da) == history(db)
    assert len(db.history) == len(scenemark.open(segmented).history) + 8
    np.testing.assert_array_equal(partition(da.region), partition(db.region))
    names = lambda d: [d.labels[i].name if i >= 0 else None for i in d.label]
    assert names(da) == names(db)
    # The lines the CLI prints are the outcomes' (ids aside: each run mints its own).
    for step, (line, outcome) in enumerate(zip(said_cli, outcomes)):
        assert outcome.change is not None
        if step in (5, 6):  # undo and redo print the title of what they did
            assert line == outcome.said == outcome.change.title
            continue
        ops = sum(outcome.change.ops.values())
        expected = f"{outcome.said} (change {outcome.change.index}: {ops} ops)"
        assert HEX.sub("X", line) == HEX.sub("X", expected)


def test_edits_are_journaled_as_they_happen_and_the_cli_sees_them(cli, segmented, tmp_path):
    path = tmp_path / "doc.smk"
    shutil.copyfile(segmented, path)
    before = len(scenemark.open(path).history)
    with scenemark.edit(path) as doc:
        doc.create_label("lamp")
        # Journaled before the call returned: a reader (the CLI) sees it at once.
        info = cli.json("info", path, "--json")
        assert info["history"]["changes"] == before + 1 and info["journal"]["changes"] == 1
        # One writer at a time, the CLI as well as Python.
        r = cli.run("labels", "create", path, "sofa", check=False)
        assert r.returncode == 5 and "is being edited by another process" in r.stderr
        with pytest.raises(scenemark.ConflictError) as e:
            scenemark.edit(path)
        assert r.stderr.strip() == f"scenemark: error: {e.value}" and e.value.exit_code == 5
        assert doc.labels[-1].name == "lamp" or "lamp" in [l.name for l in doc.labels]
    # Leaving is the end of a command: the same file state as after the CLI's own edit, the
    # journal folded into a whole file (spec/cli.md CLI-20).
    cli.run("labels", "create", path, "sofa")
    info = cli.json("info", path, "--json")
    assert info["history"]["changes"] == before + 2 and info["journal"]["changes"] == 0


def test_nothing_changed_records_nothing(segmented, tmp_path):
    path = tmp_path / "doc.smk"
    shutil.copyfile(segmented, path)
    with scenemark.edit(path) as doc:
        doc.create_label("lamp")
        r = doc.regions[0].id
        assert doc.label("lamp", regions=[r]).change is not None
        again = doc.label("lamp", regions=[r])
        assert again.change is None and again.said.startswith("labelled")
        n = len(doc.history)
    assert len(scenemark.open(path).history) == n


def test_apply_oplog_commits_what_log_oplog_wrote(cli, segmented, tmp_path):
    source, target = tmp_path / "s.smk", tmp_path / "t.smk"
    shutil.copyfile(segmented, source)
    shutil.copyfile(segmented, target)
    cli.run("labels", "create", source, "lamp")
    cli.run("labels", "create", source, "desk")
    oplog = tmp_path / "changes.jsonl"
    lines = cli.run("log", source, "--oplog").stdout.splitlines()
    n = len(scenemark.open(segmented).history)
    oplog.write_text("\n".join(lines[n:]) + "\n")
    with scenemark.edit(target) as doc:
        assert doc.apply_oplog(oplog) == 2
        assert [l.name for l in doc.labels][-2:] == ["lamp", "desk"] or {"lamp", "desk"} <= {l.name for l in doc.labels}
    assert scenemark.open(target).content_hash == scenemark.open(source).content_hash


def test_a_closed_session_says_so(segmented, tmp_path):
    path = tmp_path / "doc.smk"
    shutil.copyfile(segmented, path)
    session = scenemark.edit(path)
    session.close()
    with pytest.raises(scenemark.UsageError, match="closed"):
        session.create_label("x")
    with scenemark.edit(path) as doc:  # the lock went with the close
        doc.create_label("x")
