#!/usr/bin/python3
"""bench_agreement.py — does the Bullet validator agree with the planner? (docs/benchmarks.md)

For each scenario, runs `pliant pipeline` (A* path classes of the p sweep, every variant asked for,
replayed by a local pliant-validator) and reports per variant:
  * how many path classes replayed ok / diverged,
  * Spearman's rho between planned deformation and simulated volume loss (sum over waypoints), and
    between planned deformation and the sensitivity-weighted loss Σ S_material · loss_material (the
    planner's Eq. 1 weights every point by the sensitivity S of what it deforms; Bullet measures
    volume, so scenes with several sensitivities compare only once loss is weighted the same way),
  * the environment loss of every zero-deformation class relative to the straight-through class (the
    class with the largest planned deformation), as the worst waypoint (max_env_volume_lost_m3) and
    as the sum over waypoints,
  * the replay wall time per class.
With --converge it replays the same trajectories again with time_step / 2 and with speed / 2 and
reports the relative change of each class's simulated loss.

Usage: tools/bench_agreement.py [--variants all] [--converge] [--reuse DIR] [-o report.md] SCENARIO...
Run from a build: PLIANT (default build/tools/pliant) and PLIANT_VALIDATOR are found next to it.
Uses Debian's /usr/bin/python3 with python3-yaml (tools/deps.sh installs it).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

import yaml


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    r = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0 + 1.0  # average rank of ties
        i = j + 1
    return r


def spearman(x, y):
    if len(x) < 3:
        return float("nan")
    rx, ry = ranks(x), ranks(y)
    mx, my = sum(rx) / len(rx), sum(ry) / len(ry)
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    sxx = sum((a - mx) ** 2 for a in rx)
    syy = sum((b - my) ** 2 for b in ry)
    return sxy / (sxx * syy) ** 0.5 if sxx > 0 and syy > 0 else float("nan")


def sensitivities(scenario, variant):
    """Material name -> S, and the robot's S, with the variant's overrides applied."""
    doc = yaml.safe_load(open(scenario))
    mats = {}
    for name, m in (doc.get("materials") or {}).items():
        mats[name] = 0.0 if m == "rigid" else float(m.get("sensitivity", 0.0))
    robot = doc.get("robot", {}).get("material", "rigid")
    s_robot = 0.0 if robot == "rigid" else float(robot.get("sensitivity", 0.0)) if isinstance(robot, dict) else mats.get(robot, 0.0)
    over = (doc.get("variants") or {}).get(variant) or {}
    for name, m in (over.get("materials") or {}).items():
        mats[name] = 0.0 if m == "rigid" else float(m.get("sensitivity", 0.0))
    if "robot" in over:
        r = over["robot"]
        s_robot = 0.0 if r == "rigid" else float(r.get("sensitivity", 0.0))
    for obj in doc.get("environment") or []:  # inline materials are named after their object
        m = obj.get("material")
        if isinstance(m, dict):
            mats[obj["name"]] = float(m.get("sensitivity", 0.0))
    return mats, s_robot


def weighted_sum(result, mats, s_robot):
    total = 0.0
    for w in result["waypoints"]:
        total += s_robot * w["robot_volume_lost_m3"]
        for name, v in w["env_volume_lost_by_material"].items():
            total += mats.get(name, 1.0) * v
    return total


def run_pipeline(pliant, scenario, out, variants, sets, reuse=False):
    if reuse and os.path.exists(os.path.join(out, "results.csv")):
        return read_rows(out)
    cmd = [pliant, "pipeline", scenario, "-o", out, "-q"]
    if variants:
        cmd += ["--variants", variants]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    return read_rows(out)


def read_rows(out):
    with open(os.path.join(out, "results.csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        v = os.path.join(out, "validations", r["id"] + ".json")
        r["result"] = json.load(open(v)) if os.path.exists(v) else None
    return rows


def fmt(x, spec=".3g"):
    return "—" if x is None or x != x else format(x, spec)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scenarios", nargs="+")
    ap.add_argument("--variants", default="", help="all, or a comma list (default: the scenario as written)")
    ap.add_argument("--converge", action="store_true", help="also replay with time_step/2 and speed/2")
    ap.add_argument("--pliant", default=os.environ.get("PLIANT", "build/tools/pliant"))
    ap.add_argument("-o", "--output", help="write the Markdown report here too")
    ap.add_argument("--reuse", help="work folder of an earlier run: reuse its pipeline outputs")
    a = ap.parse_args()
    lines = []
    work = a.reuse or tempfile.mkdtemp(prefix="pliant_agreement_")
    reuse = bool(a.reuse)
    for sc in a.scenarios:
        name = os.path.splitext(os.path.basename(sc))[0]
        base = run_pipeline(a.pliant, sc, os.path.join(work, name), a.variants, [], reuse)
        conv = {}
        if a.converge:
            cfg = next(r["result"]["settings"] for r in base if r["result"])
            conv["time_step/2"] = run_pipeline(a.pliant, sc, os.path.join(work, name + "_dt2"), a.variants,
                                               ["time_step=%.17g" % (cfg["time_step"] / 2)], reuse)
            conv["speed/2"] = run_pipeline(a.pliant, sc, os.path.join(work, name + "_v2"), a.variants,
                                           ["speed=%.17g" % (cfg["speed"] / 2)], reuse)
        for variant in sorted({r["variant"] for r in base}):
            rows = [r for r in base if r["variant"] == variant]
            ok = [r for r in rows if r["status"] == "ok"]
            bad = [r for r in rows if r["status"] != "ok"]
            planned = [float(r["planned_cost"]) for r in ok]
            sim = [r["result"]["totals"]["volume_lost_sum_m3"] for r in ok]
            rho = spearman(planned, sim)
            mats, s_robot = sensitivities(sc, variant)
            weighted = [weighted_sum(r["result"], mats, s_robot) for r in ok]
            rho_w = spearman(planned, weighted)
            lines.append("### %s%s\n" % (name, " / " + variant if variant else ""))
            lines.append("%d path classes: %d ok, %d not ok (%s); Spearman rho(planned, simulated) = %s, "
                         "with S-weighted loss = %s\n" % (
                len(rows), len(ok), len(bad), ", ".join("%s %s" % (r["id"], r["status"]) for r in bad) or "none",
                fmt(rho, ".3f"), fmt(rho_w, ".3f")))
            head = "| class | planned deformation | sim loss sum m³ | S-weighted sum m³ | max env loss m³ | torn m³ | replay wall s |"
            sep = "|---|---|---|---|---|---|---|"
            if conv:
                head += " Δ time_step/2 | Δ speed/2 |"
                sep += "---|---|"
            lines += [head, sep]
            for r in rows:
                t = r["result"]["totals"] if r["result"] else None
                cells = [r["id"], r["planned_cost"], fmt(t and t["volume_lost_sum_m3"]),
                         fmt(weighted_sum(r["result"], mats, s_robot) if t else None),
                         fmt(t and t["max_env_volume_lost_m3"]), fmt(t and t.get("torn_volume_m3")),
                         fmt(t and t["wall_time"], ".1f")]
                for key in conv:
                    other = next((o for o in conv[key] if o["id"] == r["id"]), None)
                    if t and other and other["result"] and t["volume_lost_sum_m3"] > 0:
                        d = other["result"]["totals"]["volume_lost_sum_m3"] / t["volume_lost_sum_m3"] - 1
                        cells.append("%+.0f %%" % (100 * d) + ("" if other["status"] == "ok" else " (%s)" % other["status"]))
                    else:
                        cells.append("—")
                lines.append("| " + " | ".join(cells) + " |")
            if ok:
                straight = max(ok, key=lambda r: float(r["planned_cost"]))
                st = straight["result"]["totals"]
                for z in [r for r in ok if float(r["planned_cost"]) == 0]:
                    zt = z["result"]["totals"]
                    lines.append("\nzero-deformation %s vs straight-through %s: max env loss %s %%, sum %s %%" % (
                        z["id"], straight["id"],
                        fmt(100 * zt["max_env_volume_lost_m3"] / st["max_env_volume_lost_m3"] if st["max_env_volume_lost_m3"] else None, ".2f"),
                        fmt(100 * zt["volume_lost_sum_m3"] / st["volume_lost_sum_m3"] if st["volume_lost_sum_m3"] else None, ".2f")))
            lines.append("")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.output:
        with open(a.output, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
