#!/usr/bin/python3
"""Memory traffic per warp of the device pair kernels on real beds (a model,
not a measurement): build/tumbler_warp_traffic on three settled beds, every
layout, strategy, particle order and precision, and its L2 at half and twice
50 MiB on the largest.

    perf/warp_traffic.py [--work runs/perf] [--out perf/results] [--copies 52]

The beds, made once and kept under --work: bench_20k settled 0.25 s (the bed
of perf/ab.py, settled_bed_for), inputs/fig4_d25.toml poured and settled 0.6
s with the drum still (tumbler.rotation_start = 100 s), and bench_20k
extended to --copies copies with `tumbler extend` (52: 1004744 particles).
The tool needs a build configured with -DTUMBLER_BUILD_EXPERIMENTS=ON.
Writes OUT/warp_traffic.{csv,md} and WORK/warp_traffic_arrays.csv (every
kernel's and array's tallies).
"""
import argparse
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import ROOT, TUMBLER, run, settle_bed, settled_bed_for  # noqa: E402

TOOL = os.path.join(ROOT, "build", "tumbler_warp_traffic")
LAYOUTS = ["csr", "ell", "team8", "team32"]
ORDERS = ["cell", "gid", "shuffled", "species-cell"]


def env1():
    e = {k: v for k, v in os.environ.items() if not k.startswith("OMP_")}
    e.update(OMP_NUM_THREADS="1", OMP_PROC_BIND="false", OMP_WAIT_POLICY="passive")
    return e


def beds(work, copies):
    _, bench = settled_bed_for(os.path.join(ROOT, "inputs", "bench_20k.toml"), work, 0.25, tag="warp")
    fig4 = os.path.join(work, "fig4_d25-poured")
    settle_bed(os.path.join(ROOT, "inputs", "fig4_d25.toml"), fig4, 0.6, env1(),
               extra=["--set", "tumbler.rotation_start=100"], tag="warp")
    big = os.path.join(work, f"bench_20k-x{copies}")
    if not os.path.isdir(big) or not any(f.startswith("checkpoint-") for f in os.listdir(big)):
        print(f"[warp] extending {bench} x {copies}", flush=True)
        run([TUMBLER, "extend", bench, "--copies", str(copies), "--out", big, "--force"])
    return [("bench_20k", bench), ("fig4_d25", fig4), (f"bench_20k-x{copies}", big)]


def fmt_rate(r):
    return "in L2" if float(r) == 0 else f"{float(r):.3g}"


def dram_cell(r):
    """The step's DRAM bytes per particle-step and the modelled rate ("in L2" below half a byte)."""
    b = float(r["dram_bytes_step"])
    return "in L2" if b < 0.5 else f"{b:.0f} B, {float(r['modelled_rate_step']):.3g}"


def table(rows, cols):
    out = ["| " + " | ".join(c for c, _ in cols) + " |", "|" + "---|" * len(cols)]
    for r in rows:
        out.append("| " + " | ".join(f(r) for _, f in cols) + " |")
    return "\n".join(out)


def pivot(rows, beds_, strategies, cell):
    """Rows bed x order x strategy, a column per layout, cell(row) in each."""
    key = {(r["bed"], r["order"], r["pairs"], r["layout"]): r for r in rows}
    out = ["| bed | order | pairs | " + " | ".join(LAYOUTS) + " |", "|" + "---|" * (3 + len(LAYOUTS))]
    for b in beds_:
        for o in ORDERS:
            for s in strategies:
                if (b, o, s, "csr") not in key:
                    continue
                out.append(f"| {b} | {o} | {s} | " + " | ".join(cell(key[(b, o, s, v)]) for v in LAYOUTS) + " |")
    return "\n".join(out)


def where_dram_goes(arrays_csv, bed, configs):
    """Per array, the pair kernels' DRAM bytes (fetched + written back) per particle-step, double."""
    if not os.path.exists(arrays_csv):
        return []
    sums, n = {}, 0
    for r in csv.DictReader(open(arrays_csv)):
        if r["bed"] != bed or r["real"] != "double" or not r["kernel"].startswith("forces"):
            continue
        c = (r["order"], r["pairs"], r["layout"])
        if c not in configs:
            continue
        n = int(r["n"])
        b = 32.0 * (int(r["dram_read_sectors"]) + int(r["dram_write_sectors"]))
        sums.setdefault(r["array"], {}).setdefault(c, 0.0)
        sums[r["array"]][c] += b
    if not n:
        return []
    arrays = sorted(sums, key=lambda a: -max(sums[a].values()))
    out = ["| array | " + " | ".join(f"{o}, {s}, {v}" for o, s, v in configs) + " |", "|" + "---|" * (1 + len(configs))]
    for a in arrays:
        if max(sums[a].values()) / n < 1:
            continue
        out.append(f"| {a} | " + " | ".join(f"{sums[a].get(c, 0) / n:.0f}" for c in configs) + " |")
    out.append("| all | " + " | ".join(f"{sum(sums[a].get(c, 0) for a in sums) / n:.0f}" for c in configs) + " |")
    return out


def write_md(path, rows, commands, names, arrays_csv=None, commit=""):
    d = [r for r in rows if r["real"] == "double" and float(r["l2_mib"]) == 50]
    f = [r for r in rows if r["real"] == "float" and float(r["l2_mib"]) == 50]
    big = names[-1]
    lines = [
        "# Memory traffic per warp of the device pair kernels (modelled)",
        "",
        "Modelled, not measured: `perf/warp_traffic.cpp` replays the address stream of one step of the GPU",
        "kernels (half kick + drift, ghost copy, pair kernels) warp by warp on each bed and counts",
        "the 32-byte sectors of every warp-wide request and the DRAM bytes under a 50 MiB L2 model",
        "(docs/performance.md, \"Memory traffic per warp\", gives the model and its limits). The",
        "modelled particle-steps/s are 3.35e12 B/s (an H100's DRAM) over the step's DRAM bytes per",
        "particle-step: a bound from DRAM traffic alone, not a GPU timing. \"in L2\": the step's data",
        "stay in the L2 from one step to the next, so the model gives no DRAM bound.",
        *([f"The tool of {commit}." ] if commit else []),
        "",
        "```",
        *commands,
        "```",
        "",
        "## The beds",
        "",
    ]
    seen = {}
    for r in d:
        seen.setdefault((r["bed"], r["order"]), r)
    lines.append(table(sorted(seen.values(), key=lambda r: (names.index(r["bed"]), ORDERS.index(r["order"]))), [
        ("bed", lambda r: r["bed"]), ("order", lambda r: r["order"]), ("particles", lambda r: r["n"]),
        ("slots per row", lambda r: f"{float(r['slots_per_row']):.2f}"),
        ("touching", lambda r: f"{100 * float(r['touching']):.0f} %")]))
    lines += [
        "",
        "## Double precision: sectors per request / load efficiency (pair kernels)",
        "",
        pivot(d, names, ["both", "once", "once-atomic"],
              lambda r: f"{float(r['sectors_per_request']):.2f} / {float(r['load_efficiency']):.2f}"),
        "",
        "## Double precision: DRAM bytes per particle-step (step) and modelled particle-steps/s",
        "",
        pivot(d, names, ["both", "once", "once-atomic"],
              dram_cell),
        "",
        "## Float: DRAM bytes per particle-step (step) and modelled particle-steps/s",
        "",
        pivot(f, [big], ["both", "once", "once-atomic"],
              dram_cell),
        "",
        f"## The L2's size ({big}, double, cell order)",
        "",
    ]
    sens = [r for r in rows if r["bed"] == big and r["real"] == "double" and r["order"] == "cell"
            and r["pairs"] in ("both", "once") and r["layout"] in ("csr", "ell", "team8")]
    sens.sort(key=lambda r: (r["pairs"], LAYOUTS.index(r["layout"]), float(r["l2_mib"])))
    lines.append(table(sens, [
        ("pairs", lambda r: r["pairs"]), ("layout", lambda r: r["layout"]), ("L2 MiB", lambda r: r["l2_mib"]),
        ("DRAM B/particle-step (pairs)", lambda r: f"{float(r['dram_bytes_pairs']):.0f}"),
        ("DRAM B/particle-step (step)", lambda r: f"{float(r['dram_bytes_step']):.0f}"),
        ("modelled particle-steps/s (step)", lambda r: fmt_rate(r["modelled_rate_step"]))]))
    configs = [("cell", "both", "csr"), ("cell", "once", "csr"), ("cell", "both", "ell"), ("shuffled", "both", "csr"),
               ("shuffled", "once", "csr")]
    where = where_dram_goes(arrays_csv or "", big, configs)
    if where:
        lines += ["", f"## Where the DRAM bytes go ({big}, double, pair kernels, B/particle-step)", "", *where,
                  "", "(a line dirtied in one kernel and evicted in the next counts in the latter)"]
    for real, sel in (("double", d), ("float", f)):
        for b in names:
            rs = [r for r in sel if r["bed"] == b]
            if not rs:
                continue
            rs.sort(key=lambda r: (ORDERS.index(r["order"]), r["pairs"], LAYOUTS.index(r["layout"])))
            lines += ["", f"## All figures: {b}, {real}", "", table(rs, [
                ("order", lambda r: r["order"]), ("pairs", lambda r: r["pairs"]), ("layout", lambda r: r["layout"]),
                ("sectors/request", lambda r: f"{float(r['sectors_per_request']):.2f}"),
                ("load efficiency", lambda r: f"{float(r['load_efficiency']):.3f}"),
                ("sector B/p-step (pairs)", lambda r: f"{float(r['sector_bytes_pairs']):.0f}"),
                ("footprint B/p-step (pairs)", lambda r: f"{float(r['footprint_bytes_pairs']):.0f}"),
                ("DRAM B/p-step (pairs)", lambda r: f"{float(r['dram_bytes_pairs']):.0f}"),
                ("DRAM B/p-step (step)", lambda r: f"{float(r['dram_bytes_step']):.0f}"),
                ("modelled p-steps/s (step)", lambda r: "in L2" if float(r["dram_bytes_step"]) < 0.5
                 else fmt_rate(r["modelled_rate_step"])),
                ("no L2 reuse (step)", lambda r: fmt_rate(r["modelled_rate_step_no_reuse"])),
                ("lane use", lambda r: f"{float(r['lane_use']):.2f}"),
                ("pair data MB (padding)", lambda r: f"{float(r['pair_data_mb']):.0f} ({float(r['padding']):.2f}x)")])]
    lines += ["", "Columns: sectors/request and load efficiency (the distinct bytes the lanes ask for over the",
              "sectors' bytes; loads only) over the pair kernels' requests; sector B: the requests' sectors x 32,",
              "what leaves the SMs' load/store units (the L2's traffic if the L1 caught nothing: the model has no",
              "L1); footprint: the distinct sectors the pair kernels touch in a step; DRAM B: sectors fetched",
              "and dirty sectors written back; no L2 reuse: the rate if every sector came from DRAM; lane use:",
              "active lanes in the slot loops' warp iterations; padding: the pair data's slots as laid out over",
              "the list's. \"pairs\" are the pair kernels (forces*), \"step\" adds the half kick + drift and",
              "the ghost copy.", ""]
    with open(path, "w") as fh:
        fh.write("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "perf"))
    ap.add_argument("--out", default=os.path.join(ROOT, "perf", "results"))
    ap.add_argument("--copies", type=int, default=52)
    a = ap.parse_args()
    if not os.path.exists(TOOL):
        sys.exit(f"{TOOL} missing: configure with -DTUMBLER_BUILD_EXPERIMENTS=ON and build")
    os.makedirs(a.work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    out_csv = os.path.join(a.out, "warp_traffic.csv")
    arrays = os.path.join(a.work, "warp_traffic_arrays.csv")
    for p in (out_csv, arrays):
        if os.path.exists(p):
            os.remove(p)
    commands = []
    bed_list = beds(a.work, a.copies)
    for name, bed in bed_list:
        runs = [[]]
        if name == bed_list[-1][0]:
            runs += [["--variants", "csr,ell,team8", "--strategies", "both,once", "--orders", "cell",
                      "--precisions", "double", "--l2-mib", str(m)] for m in (25, 100)]
        for extra in runs:
            cmd = [TOOL, bed, "--label", name, "--csv", out_csv] + extra + ([] if extra else ["--arrays-csv", arrays])
            shown = " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in cmd)
            commands.append("OMP_NUM_THREADS=1 " + shown)
            print(f"[warp] {shown}", flush=True)
            p = subprocess.run(cmd, env=env1(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if p.returncode != 0:
                sys.exit(p.stdout[-3000:])
    rows = list(csv.DictReader(open(out_csv)))
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                            text=True).stdout.strip()
    write_md(os.path.join(a.out, "warp_traffic.md"), rows, ["perf/warp_traffic.py   # makes the beds, then:"] + commands,
             [n for n, _ in bed_list], arrays, commit)
    print(f"[warp] wrote {out_csv} and {os.path.join(a.out, 'warp_traffic.md')}")


if __name__ == "__main__":
    main()
