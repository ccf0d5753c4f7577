"""Errors come back as scenemark.Error subclasses with the CLI's exit code and message."""

import shutil

import pytest

import scenemark


def cli_error(cli, *args):
    r = cli.run(*args, check=False)
    assert r.returncode != 0, r.stdout
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("scenemark: error: "), r.stderr
    return r.returncode, line[len("scenemark: error: "):]


def same_error(cli, cli_args, call, cls):
    code, message = cli_error(cli, *cli_args)
    with pytest.raises(cls) as e:
        call()
    assert (e.value.exit_code, str(e.value)) == (code, message)
    assert isinstance(e.value, scenemark.Error)
    return e.value


def test_a_missing_document(cli, tmp_path):
    missing = tmp_path / "missing.smk"
    e = same_error(cli, ["info", missing], lambda: scenemark.open(missing), scenemark.IoError)
    assert e.kind == "i/o error" and str(missing) in str(e)


def test_a_damaged_document(cli, tmp_path):
    bad = tmp_path / "bad.smk"
    bad.write_bytes(b"not a scenemark document at all" * 10)
    same_error(cli, ["info", bad], lambda: scenemark.open(bad), scenemark.InvalidInputError)


def test_an_unknown_region(cli, segmented, tmp_path):
    path = tmp_path / "doc.smk"
    shutil.copyfile(segmented, path)
    real = scenemark.open(path).regions[0].id

    def merge():
        with scenemark.edit(path) as doc:
            doc.merge([real, 0x1234])

    e = same_error(cli, ["merge", path, f"{real:016x}", f"{0x1234:016x}"], merge, scenemark.InvalidInputError)
    assert e.kind == "not found"


def test_an_unknown_label(cli, segmented, tmp_path):
    path = tmp_path / "doc.smk"
    shutil.copyfile(segmented, path)
    region = scenemark.open(path).regions[0].id

    def label():
        with scenemark.edit(path) as doc:
            doc.label("no such label", regions=[region])

    same_error(cli, ["label", path, "no such label", "--region", f"{region:016x}"], label, scenemark.InvalidInputError)


def test_a_bad_op_log_changes_nothing(cli, segmented, tmp_path):
    path = tmp_path / "doc.smk"
    shutil.copyfile(segmented, path)
    log = tmp_path / "bad.jsonl"
    log.write_text('{"title": "x", "ops": [{"op": "no_such_op"}]}\n')
    before = scenemark.open(path).content_hash

    def apply():
        with scenemark.edit(path) as doc:
            doc.apply_oplog(log)

    same_error(cli, ["apply", path, log], apply, scenemark.InvalidInputError)
    assert scenemark.open(path).content_hash == before


def test_a_missing_mesh(cli, tmp_path):
    same_error(cli, ["import", tmp_path / "none.ply", "-o", tmp_path / "x.smk"],
               lambda: scenemark.import_mesh(tmp_path / "none.ply", output=tmp_path / "x.smk"), scenemark.Error)
    assert not (tmp_path / "x.smk").exists()


def test_an_existing_output(cli, room, tmp_path):
    cli.run("export", "ply", room / "scene.smk", "-o", tmp_path / "m.ply")
    (tmp_path / "x.smk").write_bytes(b"")
    same_error(cli, ["import", tmp_path / "m.ply", "-o", tmp_path / "x.smk"],
               lambda: scenemark.import_mesh(tmp_path / "m.ply", output=tmp_path / "x.smk"), scenemark.Error)


def test_truth_over_another_mesh(cli, room, segmented, tmp_path):
    other = tmp_path / "other"
    cli.run("generate", "--seed", 6, "--vertices", 10000, "--frames", 1, "--width", 64, "--height", 48, "-o", other)
    same_error(cli, ["eval", "oce", segmented, "--truth", other / "ground_truth.smk"],
               lambda: scenemark.evaluate_oce(segmented, truth=other / "ground_truth.smk"), scenemark.Error)


def test_bad_segment_options(cli, room, tmp_path):
    path = tmp_path / "doc.smk"
    shutil.copyfile(room / "scene.smk", path)
    same_error(cli, ["segment", path, "--gamma", "-1"], lambda: scenemark.segment(path, gamma=-1), scenemark.Error)


def test_usage_errors_are_their_own_kind():
    with pytest.raises(scenemark.UsageError) as e:
        scenemark.evaluate_oce("a.smk", truth="b.smk", level="face")
    assert e.value.exit_code == 2 and isinstance(e.value, scenemark.Error)
