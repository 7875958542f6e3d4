#!/usr/bin/python3
"""The tuning study (issue 11): one method's defaults chosen on the validation split.

Usage:
  [MODELSEG_BIN=path/to/modelseg] scripts/tune.py METHOD [--round 1|2] [--library-from CHOSEN_JSON]
                                                  [--work build/tuning] [--out results/tuning]
  METHOD: point-based, segment-based or ppf-opencv

Rounds: round 1 (benchmarks/tuning/*.json, results/tuning/<method>/) searched from the defaults
before the study. Round 2 (benchmarks/tuning/round2/, results/tuning/round2/<method>/) is the
same protocol run again from round 1's choice, after the speed work had made the SHOT methods
about three times cheaper, so that settings round 1 had to leave out for time (5 mm keypoints
and below) compete; its base.json pins round 1's choice in the same way, and it adds four keys
to stage 2 for every method (matching distance, consensus size, ICP reach, fewest supported
points). The work folder and the output gain a round2/ level.

benchmarks/tuning/base.json pins the values the study started from (the defaults before it:
grouping threshold 4, 8 hypotheses, 2 neighbours, adaptive start 25, brute-force matching, ICP
reach 15 mm, 8 ppf poses), so that a re-run with today's (tuned) defaults searches from the same
point and gives the same records.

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
  stage 3  finer: the support radius (ppf: the scene sampling distance) half a coarse step (half
           the smallest gap between its stage-1 values) either side of the choice, with the
           stage-2 choice, and the two best single-key changes of stage 2 that improve on stage 1
           combined (the best, and the best of another key).

Choice, at every stage: among the settings within the time budget (median over scenes of the
method's CPU seconds per scene at most 6, i.e. 3 s of wall time on 2 fully used cores; CPU time
rather than wall time because the machine the study runs on is shared), the highest validation
average recognition rate (mean over models, model `average`, category `all`); ties go to the
faster. Writes OUT/<method>/: chosen.json (the overrides, the validation numbers, every
candidate), each stage's sweep_recognition.csv and sweep_timings.csv rows of that method, and
the grids stages 2 and 3 were run with.

The model library (support radius, model keypoints) is one stage every method reads, so it can
take one value only. --library-from OTHER/chosen.json runs this method's choice once more with
the other study's library keys (in chosen.json as at_shared_library): the defaults take the
baseline's library, so that the baseline is never run away from its own choice, and the
segment-based method's best setting at that library.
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
# the key stage 3 searches finer.
STAGE1 = {
    "point-based": ("stage1_descriptors.json", "stage1", "library.descriptor.support_radius"),
    "segment-based": ("stage1_descriptors.json", "stage1", "library.descriptor.support_radius"),
    "ppf-opencv": ("stage1_ppf.json", os.path.join("ppf", "stage1"), "ppf_opencv.generator.scene_distance"),
}
# Per round: the folder of its base.json and grids, and the subfolder of --work and --out.
# Round 2 also widens stage 1 where its choice lies on the grid's edge (edge_extension).
ROUNDS = {1: (TUNING, "", False), 2: (os.path.join(TUNING, "round2"), "round2", True)}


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


def half_step(grid, dotted):
    """Half the smallest gap between the distinct values a grid gives the key `dotted`."""
    values = sorted({get_path(st, dotted) for st in grid["settings"] if dotted in leaf_paths(st)})
    return min(b - a for a, b in zip(values, values[1:])) / 2


def edge_extension(grid, best):
    """Round 2: the stage-1 settings one step beyond the grid's edge where `best` lies on it.

    The axes of the grid are its keys, with keys that take equal values in every setting tied
    into one axis (the model and scene keypoint spacings). On every axis where the best value
    is the smallest or the largest, one more value, a step (the gap at that edge) further out,
    joins the axis; the extension is the product of the widened axes minus the settings already
    run. Empty when the best lies inside the grid on every axis.
    """
    settings = grid["settings"]
    paths = sorted(set().union(*(leaf_paths(st) for st in settings)))
    axes = []  # (tied paths, values)
    for p in paths:
        col = [get_path(st, p) for st in settings]
        for axis in axes:
            if [get_path(st, axis[0][0]) for st in settings] == col:
                axis[0].append(p)
                break
        else:
            axes.append(([p], sorted(set(col))))
    widened = []
    for tied, values in axes:
        v = get_path(best, tied[0])
        values = list(values)
        if len(values) >= 2 and v == values[0]:
            values.insert(0, round(values[0] - (values[1] - values[0]), 6))
        elif len(values) >= 2 and v == values[-1]:
            values.append(round(values[-1] + (values[-1] - values[-2]), 6))
        widened.append((tied, values))
    if all(len(v) == len(a[1]) for (_, v), a in zip(widened, axes)):
        return []
    out = [{}]
    for tied, values in widened:
        out = [merge_all(o, [set_path(p, v) for p in tied]) for o in out for v in values]
    seen = [json.dumps(st, sort_keys=True) for st in settings]
    return [o for o in out if json.dumps(o, sort_keys=True) not in seen]


def merge_all(a, parts):
    for b in parts:
        a = merge(a, b)
    return a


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
    ap.add_argument("--round", type=int, choices=sorted(ROUNDS), default=1)
    ap.add_argument("--library-from", metavar="CHOSEN_JSON",
                    help="another method's chosen.json: also run this choice with its library keys")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "tuning"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "tuning"))
    a = ap.parse_args()
    key = a.method.replace("-", "_")
    grids, sub, extend = ROUNDS[a.round]
    work = os.path.join(a.work, sub)
    subprocess.run([os.path.join(ROOT, "scripts", "make_validation.sh")], check=True, cwd=ROOT)
    with open(os.path.join(grids, "base.json")) as f:
        base = json.load(f)
    own = merge(base, {"methods": [a.method]})  # the base configuration, this method alone
    out = os.path.join(a.out, sub, a.method)
    studied = []

    # Stage 1: the SHOT methods in one sweep; ppf alone.
    s1_grid, s1_sub, fine_key = STAGE1[a.method]
    s1_dir = os.path.join(work, s1_sub)
    s1_base = os.path.join(grids, "base.json")
    if a.method == "ppf-opencv":
        s1_base = os.path.join(work, key, "base_stage1.json")
        write_json(s1_base, own)
    with open(os.path.join(grids, s1_grid)) as f:
        grid1 = json.load(f)
    fine_step = half_step(grid1, fine_key)
    s1 = sweep(s1_base, os.path.join(grids, s1_grid), s1_dir)
    c1 = candidates(s1_dir, s1, a.method)
    best1 = choose(c1)
    studied += [dict(c, stage=1) for c in c1]
    s1_dirs = [("stage1", s1_dir)]
    ext = edge_extension(grid1, best1["overrides"]) if extend else []
    if ext:  # the choice is on the grid's edge: one step further out, this method alone
        ext_base = os.path.join(work, key, "base_stage1_ext.json")
        write_json(ext_base, own)
        ext_grid = os.path.join(work, key, "stage1_ext.json")
        write_json(ext_grid, {"settings": ext})
        ext_dir = os.path.join(work, key, "stage1_ext")
        c1x = candidates(ext_dir, sweep(ext_base, ext_grid, ext_dir), a.method)
        studied += [dict(c, stage=1, extension=True) for c in c1x]
        s1_dirs.append(("stage1_ext", ext_dir))
        write_json(os.path.join(out, "stage1_ext_grid.json"), {"settings": ext})
        best1 = choose(c1 + c1x)

    # Stage 2: the method's own keys, one at a time around the stage-1 choice.
    m_base = merge(own, best1["overrides"])
    m_base_file = os.path.join(work, key, "base_stage2.json")
    write_json(m_base_file, m_base)
    s2_dir = os.path.join(work, key, "stage2")
    s2_grid = os.path.join(grids, "stage2_%s.json" % key)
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
    # The best change, and the best one of another key (two values of one key do not combine).
    others = [st for st in improving[1:] if leaf_paths(st) != leaf_paths(improving[0])] if improving else []
    if others:
        settings3.append(merge(improving[0], others[0]))
    s3_base = merge(own, best2["overrides"])
    s3_base_file = os.path.join(work, key, "base_stage3.json")
    write_json(s3_base_file, s3_base)
    s3_grid = os.path.join(work, key, "stage3.json")
    write_json(s3_grid, {"settings": settings3})
    s3_dir = os.path.join(work, key, "stage3")
    s3 = sweep(s3_base_file, s3_grid, s3_dir)
    c3 = candidates(s3_dir, s3, a.method)
    for c in c3:
        c["overrides"] = merge(best2["overrides"], c["overrides"])
    studied += [dict(c, stage=3) for c in c3]
    best = choose([best2] + c3)

    # The model library is one stage every method reads, so its keys take one value: with
    # --library-from, this method's choice is also run with that study's library keys.
    shared = None
    if a.library_from:
        with open(a.library_from) as f:
            library = json.load(f)["chosen"]["overrides"].get("library", {})
        if library != best["overrides"].get("library", {}):
            overrides = dict(copy.deepcopy(best["overrides"]), library=library)
            sh_base = os.path.join(work, key, "base_shared.json")
            write_json(sh_base, own)
            sh_grid = os.path.join(work, key, "shared.json")
            write_json(sh_grid, {"settings": [overrides]})
            sh_dir = os.path.join(work, key, "shared")
            shared = dict(candidates(sh_dir, sweep(sh_base, sh_grid, sh_dir), a.method)[0],
                          library_from=os.path.relpath(a.library_from, ROOT))
            s1_dirs.append(("shared_library", sh_dir))

    for name, d in s1_dirs + [("stage2", s2_dir), ("stage3", s3_dir)]:
        for table in ("sweep_recognition.csv", "sweep_timings.csv"):
            keep_rows(os.path.join(d, table), os.path.join(out, "%s_%s" % (name, table)), a.method)
    write_json(os.path.join(out, "stage2_grid.json"), grid2)
    write_json(os.path.join(out, "stage3_grid.json"), {"settings": settings3})
    write_json(os.path.join(out, "chosen.json"), {
        "method": a.method, "round": a.round, "split": "validation", "budget_median_cpu_s_per_scene": BUDGET_CPU_S,
        "chosen": best, "candidates": studied, "at_shared_library": shared})
    print("tune: %s chose %s: validation average %.2f %%, median %.2f s CPU per scene" %
          (a.method, json.dumps(best["overrides"]), best["rate"], best["median_cpu_s"]))
    if shared:
        print("tune: with the library of %s: %.2f %%, median %.2f s CPU per scene" %
              (shared["library_from"], shared["rate"], shared["median_cpu_s"]))


if __name__ == "__main__":
    main()
