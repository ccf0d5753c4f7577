#!/usr/bin/env python3
"""python_bench: the scenemark Python module against the CLI, whole process each, in one run.

  python_bench.py [--quick] [--cli build/cli/scenemark] [--pythonpath build/python]

- open a 1.5M-vertex labelled document and touch every array (sum each) vs `scenemark info`:
  target ≤ 1.2 × info (issue 26);
- `label` from Python (scenemark.edit … label) vs `scenemark label`: target ≤ 1.2 ×;
- no copy of the bulk arrays: the Python process's peak memory, less the interpreter with numpy
  and the module loaded and less `scenemark info`'s peak, against the bulk arrays' bytes (a copy
  would add all of them; the derived region/label arrays, 8 bytes a vertex, are counted apart).

Runs alternate A/B and the medians are quoted. Prints a table, then one JSON line per figure
({"bench", "metric", "value", "unit", "target", "better"}), as the C++ benches do.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]

TOUCH = """
import sys, time
t0 = time.perf_counter()
import numpy as np, scenemark
t1 = time.perf_counter()
doc = scenemark.open(sys.argv[1])
s = 0
for a in (doc.positions, doc.faces, doc.colors, doc.supervertex, doc.region, doc.label):
    s += int(np.add.reduce(a, axis=None, dtype=np.int64 if a.dtype.kind in "iu" else np.float64))
t2 = time.perf_counter()
print(f"{t1 - t0:.6f} {t2 - t1:.6f}")
"""

LABEL = """
import sys, scenemark
with scenemark.edit(sys.argv[1]) as doc:
    doc.label(sys.argv[2], regions=[int(sys.argv[3], 16)])
"""

BASELINE_IMPORT = "import numpy, scenemark"


class Report:
    def __init__(self, bench):
        self.bench, self.lines = bench, []
        print(f"{bench + ' metric':44s} {'value':>14s} {'unit':6s} {'target':>12s}")

    def figure(self, metric, value, unit, target=None, better="lower"):
        mark = ""
        target_text = ""
        if target is not None:
            target_text = f"{'<=' if better == 'lower' else '>='} {target:g}"
            met = value <= target if better == "lower" else value >= target
            mark = "  ok" if met else "  MISSED"
        print(f"{metric:44s} {value:14.6g} {unit:6s} {target_text:>12s}{mark}")
        line = {"bench": self.bench, "metric": metric, "value": float(f"{value:.6g}"), "unit": unit}
        if target is not None:
            line.update(target=target, better=better)
        self.lines.append(json.dumps(line))

    def close(self):
        for l in self.lines:
            print(l)


def run(cmd, env=None):
    """Wall seconds and peak RSS (bytes) of one whole process, from the kernel's accounting."""
    start = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    out = p.stdout.read()
    err = p.stderr.read()
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - start
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed ({p.returncode}): {err.decode()}")
    return wall, usage.ru_maxrss * 1024, out.decode()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="100k vertices, 3 runs")
    ap.add_argument("--cli", default=str(ROOT / "build" / "cli" / "scenemark"))
    ap.add_argument("--pythonpath", default=str(ROOT / "build" / "python"))
    ap.add_argument("--runs", type=int, default=0)
    args = ap.parse_args()
    vertices = 100_000 if args.quick else 1_500_000
    runs = args.runs or (3 if args.quick else 7)
    env = dict(os.environ, PYTHONPATH=args.pythonpath, PYTHONDONTWRITEBYTECODE="1")
    py = [sys.executable]

    with tempfile.TemporaryDirectory() as tmp:
        room = pathlib.Path(tmp) / "room"
        subprocess.run([args.cli, "-q", "generate", "--seed", "3", "--vertices", str(vertices), "--frames", "1",
                        "--width", "64", "--height", "48", "-o", str(room)], check=True)
        doc = room / "ground_truth.smk"
        info = json.loads(subprocess.run([args.cli, "info", str(doc), "--json"], check=True, capture_output=True,
                                         text=True).stdout)
        regions = json.loads(subprocess.run([args.cli, "regions", str(doc), "--json"], check=True,
                                            capture_output=True, text=True).stdout)
        region = max(regions, key=lambda r: r["vertices"])["id"]
        for name in ("bench_a", "bench_b"):
            subprocess.run([args.cli, "-q", "labels", "create", str(doc), name], check=True, capture_output=True)
        subprocess.run([args.cli, "-q", "save", str(doc)], check=True)
        v, f = info["mesh"]["vertices"], info["mesh"]["faces"]
        bulk = v * 12 + f * 12 + v * 3 + v * 4  # positions, faces, colours, supervertex
        derived = v * 8                         # region and label, int32 each

        report = Report("python")
        # Warm the page cache and the interpreter's files once.
        run([args.cli, "info", str(doc)])
        run(py + ["-c", TOUCH, str(doc)], env)

        info_t, info_rss, touch_t, touch_rss, inproc, imports, base_rss = [], [], [], [], [], [], []
        for _ in range(runs):
            t, rss, _ = run([args.cli, "info", str(doc)])
            info_t.append(t), info_rss.append(rss)
            t, rss, out = run(py + ["-c", TOUCH, str(doc)], env)
            touch_t.append(t), touch_rss.append(rss)
            load, work = map(float, out.split())
            imports.append(load), inproc.append(work)
            _, rss, _ = run(py + ["-c", BASELINE_IMPORT], env)
            base_rss.append(rss)
        med = statistics.median
        report.figure(f"info_{v // 1000}k_wall (baseline)", med(info_t), "s")
        report.figure(f"open_touch_{v // 1000}k_wall", med(touch_t), "s", round(1.2 * med(info_t), 4))
        report.figure(f"open_touch_{v // 1000}k_ratio_to_info", med(touch_t) / med(info_t), "x", 1.2)
        report.figure("import_numpy_scenemark (in process)", med(imports), "s")
        report.figure(f"open_touch_{v // 1000}k_in_process", med(inproc), "s", round(1.2 * med(info_t), 4))

        extra = med(touch_rss) - med(base_rss) - med(info_rss)
        report.figure("info_peak_rss (baseline)", med(info_rss) / 2**20, "MiB")
        report.figure("python_numpy_module_peak_rss (baseline)", med(base_rss) / 2**20, "MiB")
        report.figure("open_touch_peak_rss", med(touch_rss) / 2**20, "MiB")
        report.figure("bulk_array_bytes (one copy would add)", bulk / 2**20, "MiB")
        report.figure("derived_region_label_bytes", derived / 2**20, "MiB")
        # A copy of the bulk arrays would put `bulk` on top of info's peak and the interpreter's.
        report.figure("peak_beyond_info_and_interpreter", extra / 2**20, "MiB", round((derived + bulk / 2) / 2**20, 2))

        cli_t, py_t = [], []
        for _ in range(runs):  # each run changes the label back: every run records a change
            t, _, _ = run([args.cli, "-q", "label", str(doc), "bench_a", "--region", region])
            cli_t.append(t)
            t, _, _ = run(py + ["-c", LABEL, str(doc), "bench_b", region], env)
            py_t.append(t)
        report.figure(f"cli_label_{v // 1000}k_wall (baseline)", med(cli_t), "s")
        report.figure(f"python_label_{v // 1000}k_wall", med(py_t), "s", round(1.2 * med(cli_t), 4))
        report.figure(f"python_label_{v // 1000}k_ratio_to_cli", med(py_t) / med(cli_t), "x", 1.2)
        report.close()


if __name__ == "__main__":
    main()
