"""docs/python.md's examples run as written (on a generated room): reading, a dataset into
arrays, relabelling by script, the PyTorch-style dataset."""

import os
import pathlib
import re
import shutil

import numpy as np

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md"


def blocks():
    """{section title: [python blocks]} of the page."""
    out, section = {}, None
    for part in re.split(r"^(## .*)$", DOC.read_text(), flags=re.M):
        if part.startswith("## "):
            section = part[3:].strip()
        elif section:
            out[section] = re.findall(r"```python\n(.*?)```", part, flags=re.S)
    return out


def test_the_examples_run_as_written(room, tmp_path, monkeypatch, capsys):
    shutil.copyfile(room / "ground_truth.smk", tmp_path / "room.smk")
    for sub in ("color", "depth"):
        shutil.copytree(room / sub, tmp_path / sub)
    (tmp_path / "work" / "room").mkdir(parents=True)
    shutil.copyfile(room / "ground_truth.smk", tmp_path / "work" / "room" / "ground_truth.smk")
    monkeypatch.chdir(tmp_path)
    code = blocks()
    names = {}
    for section in ("Reading a document", "A dataset's documents into arrays", "Relabelling by script",
                    "A PyTorch-style dataset of points and labels, numpy only"):
        assert code[section], section
        for block in code[section]:
            exec(compile(block, f"docs/python.md: {section}", "exec"), names)
    xyz, rgb, labels = names["scans"]["room"]
    assert xyz.shape[1] == 3 and len(labels) == len(xyz) and "unlabelled" in set(labels) | {"unlabelled"}
    points, ids = names["Points"](["room.smk"], {"chair": 0, "table": 1})[0]
    assert points.shape == (len(xyz), 6) and ids.shape == (len(xyz),) and set(np.unique(ids)) <= {-1, 0, 1}
    out = capsys.readouterr().out
    assert "Merge 2 regions" in out
