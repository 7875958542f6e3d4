#!/usr/bin/python3
"""The tuning study (issue 11): one method's defaults chosen on the validation split.

Usage:
  [MODELSEG_BIN=path/to/modelseg] scripts/tune.py METHOD [--work build/tuning] [--out results/tuning]
  METHOD: point-based, segment-based or ppf

benchmarks/tuning/base.json pins the values the study started from (the defaults before it:
grouping threshold 4, 8 hypotheses, 2 neighbours, adaptive start 25, brute-force matching), so
that a re-run with today's (tuned) defaults searches from the same point and gives the same
records.

Every method gets the same search and the same budget, all of it on the validation split
(benchmarks/validation, rendered into build/validation by scripts/make_validation.sh); the 24
bundled scenes (the test split) are never read here.

  stage 1  descriptor geometry, shared by both SHOT methods: SHOT support radius x keypoint spacing
           (model library and scene together), benchmarks/tuning/stage1_descriptors.json, run for
           both methods in one sweep (the methods are independent, so the records equal
           single-method runs; a second METHOD reuses the sweep with --resume); ppf's geometry
           is its own: model sampling step x scene sampling distance (both relative to the
           model diameter), benchmarks/tuning/stage1_ppf.json;
  stage 2  the method's own search, one key at a time around the stage-1 choice: the grouping
           threshold (the baseline's fixed one, the segment-based method's adaptive start), the
           hypotheses per model and the verification inlier fraction, two values each,
           benchmarks/tuning/stage2_<method>.json;
  stage 3  finer: the support radius (ppf: the scene sampling distance) half a coarse step either
           side of the choice, with the stage-2 choice, and the two best single-key changes of
           stage 2 combined.

Choice, at every stage: among the settings within the time budget (median over scenes of the
method's CPU seconds per scene at most 6, i.e. 3 s of wall time on 2 fully used cores; CPU time
rather than wall time because the machine the study runs on is shared), the highest validation
average recognition rate (mean over models, model `average`, category `all`); ties go to the
faster. Writes OUT/<method>/: chosen.json (the overrides, the validation numbers, every
candidate), each stage's sweep_recognition.csv and sweep_timings.csv rows of that method, and
the grids stages 2 and 3 were run with.
"""
import argparse
import copy
import csv
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TUNING = os.path.join(ROOT, "benchmarks", "tuning")
BUDGET_CPU_S = 6.0  # median CPU seconds per scene: 3 s wall on 2 cores
# Per method: the stage-1 grid, the sweep folder it runs in (the SHOT methods share one), and
# the key stage 3 searches finer, with half its coarse step.
STAGE1 = {
    "point-based": ("stage1_descriptors.json", "stage1", "library.descriptor.support_radius", 0.005),
    "segment-based": ("stage1_descriptors.json", "stage1", "library.descriptor.support_radius", 0.005),
    "ppf": ("stage1_ppf.json", os.path.join("ppf", "stage1"), "ppf.generator.scene_distance", 0.0075),
}


def merge(a, b):
    """b's keys over a's, recursively (a partial configuration over another)."""
    out = copy.deepcopy(a)
    for k, v in b.items():
        out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def leaf_paths(partial, prefix=""):
    """The dotted paths of a partial configuration's values."""
    out = set()
    for k, v in partial.items():
        out |= leaf_paths(v, prefix + k + ".") if isinstance(v, dict) else {prefix + k}
    return out


def get_path(partial, dotted):
    for k in dotted.split("."):
        partial = partial[k]
    return partial


def set_path(dotted, value):
    out = value
    for k in reversed(dotted.split(".")):
        out = {k: out}
    return out


def write_json(path, value):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(value, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


def sweep(base, grid, out):
    """Runs `modelseg sweep` (resumable) and returns its sweep.json."""
    cmd = [os.environ.get("MODELSEG_BIN", os.path.join(ROOT, "build", "modelseg")), "sweep", "--config", base, "--grid", grid,
           "--out", out]
    if os.path.isdir(out):
        cmd.append("--resume")
    print("tune:", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, cwd=ROOT)
    with open(os.path.join(out, "sweep.json")) as f:
        return json.load(f)


def candidates(sweep_dir, sweep_json, method):
    """One entry per setting: overrides, average rate, median CPU and wall s per scene."""
    rates, cpu, wall = {}, {}, {}
    with open(os.path.join(sweep_dir, "sweep_recognition.csv")) as f:
        for r in csv.DictReader(f):
            if (r["method"] == method and r["model"] == "average" and r["category"] == "all" and
                    r["metric"] == "recognition_rate"):
                rates[r["setting"]] = float(r["value"])
    per_scene = {}
    with open(os.path.join(sweep_dir, "sweep_timings.csv")) as f:
        for r in csv.DictReader(f):
            if r["method"] == method and r["stage"] == "total" and r.get("scene"):
                per_scene.setdefault((r["setting"], r["metric"]), []).append(float(r["value"]))
    out = []
    for s in sweep_json["settings"]:
        h = s["hash"]
        out.append({"hash": h, "overrides": s["overrides"], "rate": rates.get(h),
                    "median_cpu_s": statistics.median(per_scene.get((h, "cpu_s"), [float("nan")])),
                    "median_wall_s": statistics.median(per_scene.get((h, "wall_s"), [float("nan")]))})
    return out


def choose(cands):
    ok = [c for c in cands if c["rate"] is not None and c["median_cpu_s"] <= BUDGET_CPU_S]
    if not ok:
        sys.exit("tune: no setting within the time budget")
    return max(ok, key=lambda c: (c["rate"], -c["median_cpu_s"]))


def keep_rows(src, dst, method):
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    with open(src) as f, open(dst + ".tmp", "w", newline="") as g:
        reader = csv.DictReader(f)
        writer = csv.DictWriter(g, fieldnames=reader.fieldnames)
        writer.writeheader()
        for r in reader:
            if r["method"] == method:
                writer.writerow(r)
    os.replace(dst + ".tmp", dst)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("method", choices=sorted(STAGE1))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "tuning"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "tuning"))
    a = ap.parse_args()
    key = a.method.replace("-", "_")
    subprocess.run([os.path.join(ROOT, "scripts", "make_validation.sh")], check=True, cwd=ROOT)
    with open(os.path.join(TUNING, "base.json")) as f:
        base = json.load(f)
    out = os.path.join(a.out, a.method)
    studied = []

    # Stage 1: the SHOT methods in one sweep; ppf alone.
    s1_grid, s1_sub, fine_key, fine_step = STAGE1[a.method]
    s1_dir = os.path.join(a.work, s1_sub)
    s1_base = os.path.join(TUNING, "base.json")
    if a.method == "ppf":
        s1_base = os.path.join(a.work, key, "base_stage1.json")
        write_json(s1_base, merge(base, {"methods": [a.method]}))
    s1 = sweep(s1_base, os.path.join(TUNING, s1_grid), s1_dir)
    c1 = candidates(s1_dir, s1, a.method)
    best1 = choose(c1)
    studied += [dict(c, stage=1) for c in c1]

    # Stage 2: the method's own keys, one at a time around the stage-1 choice.
    m_base = merge(merge(base, {"methods": [a.method]}), best1["overrides"])
    m_base_file = os.path.join(a.work, key, "base_stage2.json")
    write_json(m_base_file, m_base)
    s2_dir = os.path.join(a.work, key, "stage2")
    s2_grid = os.path.join(TUNING, "stage2_%s.json" % key)
    s2 = sweep(m_base_file, s2_grid, s2_dir)
    c2 = candidates(s2_dir, s2, a.method)
    for c in c2:
        c["overrides"] = merge(best1["overrides"], c["overrides"])
    studied += [dict(c, stage=2) for c in c2]
    best2 = choose([best1] + c2)

    # Stage 3: the fine key around the choice, and the two best single-key changes combined.
    fine = get_path(best2["overrides"], fine_key)
    with open(s2_grid) as f:
        grid2 = json.load(f)
    singles = grid2["settings"]
    ranked = sorted(zip(singles, c2), key=lambda sc: -(sc[1]["rate"] or 0))
    improving = [s for s, c in ranked if c["rate"] is not None and c["rate"] > best1["rate"]]
    settings3 = []
    for v in (round(fine - fine_step, 4), round(fine + fine_step, 4)):
        settings3.append(set_path(fine_key, v))
    if len(improving) >= 2 and leaf_paths(improving[0]) != leaf_paths(improving[1]):
        settings3.append(merge(improving[0], improving[1]))
    s3_base = merge(merge(base, {"methods": [a.method]}), best2["overrides"])
    s3_base_file = os.path.join(a.work, key, "base_stage3.json")
    write_json(s3_base_file, s3_base)
    s3_grid = os.path.join(a.work, key, "stage3.json")
    write_json(s3_grid, {"settings": settings3})
    s3_dir = os.path.join(a.work, key, "stage3")
    s3 = sweep(s3_base_file, s3_grid, s3_dir)
    c3 = candidates(s3_dir, s3, a.method)
    for c in c3:
        c["overrides"] = merge(best2["overrides"], c["overrides"])
    studied += [dict(c, stage=3) for c in c3]
    best = choose([best2] + c3)

    for stage, d in ((1, s1_dir), (2, s2_dir), (3, s3_dir)):
        for table in ("sweep_recognition.csv", "sweep_timings.csv"):
            keep_rows(os.path.join(d, table), os.path.join(out, "stage%d_%s" % (stage, table)), a.method)
    write_json(os.path.join(out, "stage2_grid.json"), grid2)
    write_json(os.path.join(out, "stage3_grid.json"), {"settings": settings3})
    write_json(os.path.join(out, "chosen.json"), {
        "method": a.method, "split": "validation", "budget_median_cpu_s_per_scene": BUDGET_CPU_S,
        "chosen": best, "candidates": studied})
    print("tune: %s chose %s: validation average %.2f %%, median %.2f s CPU per scene" %
          (a.method, json.dumps(best["overrides"]), best["rate"], best["median_cpu_s"]))


if __name__ == "__main__":
    main()
