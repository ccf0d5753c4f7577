"""Fixtures of the Python suite: the scenemark executable, and generated rooms to read and edit.

ctest runs this suite with PYTHONPATH at build/python and SCENEMARK_CLI naming the executable
built beside the module; run by hand: PYTHONPATH=build/python python3 -m pytest tests/python.
"""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

SOURCE = pathlib.Path(__file__).resolve().parents[2]


def cli_path():
    return os.environ.get("SCENEMARK_CLI", str(SOURCE / "build" / "cli" / "scenemark"))


class Cli:
    """Runs the scenemark command as a user would: exit code, stdout, stderr."""

    def __init__(self, path):
        self.path = path

    def run(self, *args, check=True):
        r = subprocess.run([self.path, "--quiet", *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"scenemark {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}")
        return r

    def json(self, *args):
        return json.loads(self.run(*args).stdout)


@pytest.fixture(scope="session")
def cli():
    return Cli(cli_path())


@pytest.fixture(scope="session")
def room(cli, tmp_path_factory):
    """A generated room (scene.smk unsegmented, ground_truth.smk labelled), four small frames."""
    folder = tmp_path_factory.mktemp("generated") / "room"
    cli.run("generate", "--seed", 5, "--vertices", 20000, "--frames", 4, "--width", 160, "--height", 120, "-o", folder)
    return folder


@pytest.fixture
def copy_of(room, tmp_path):
    """copy_of("ground_truth.smk") → a fresh copy (with its frames' folders) to change."""

    def make(name, as_name=None):
        target = tmp_path / (as_name or name)
        shutil.copyfile(room / name, target)
        for sub in ("color", "depth"):
            if (room / sub).is_dir() and not (tmp_path / sub).exists():
                shutil.copytree(room / sub, tmp_path / sub)
        return target

    return make


@pytest.fixture(scope="session")
def segmented(cli, room, tmp_path_factory):
    """The room's scene segmented by the CLI (paper mode): regions to merge, split and label."""
    path = tmp_path_factory.mktemp("segmented") / "segmented.smk"
    shutil.copyfile(room / "scene.smk", path)
    cli.run("segment", path)
    cli.run("save", path)
    return path
