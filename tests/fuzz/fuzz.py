#!/usr/bin/python3
"""Fuzz tumbler's input paths: scene files (through `check` and a few steps of
`run`) and checkpoints (byte flips, truncation, foreign and renamed files).

    tests/fuzz/fuzz.py TUMBLER [--scenes N] [--checkpoints M] [--seed S]
                       [--time-limit SECONDS] [--work DIR] [--keep-failures DIR]
                       [--batch K] [--run-fraction F]

A case fails when tumbler dies by a signal, hangs past its timeout, exits with
an unexpected code (1 is an uncaught error), or refuses with a message that
names nothing (bad input must name the file, key or flag). Scenes come from
inputs/ci.toml by random mutations (a line dropped, duplicated or cut; a value
replaced by an odd token; a key misspelt; garbage bytes). A scene that passes
`check` with at most 20000 particles also runs 20 steps (a share F of them
with --run-fraction; --batch K checks K scenes per process, for long runs). Checkpoints come from
a short run of inputs/ci.toml. Failing inputs are copied to --keep-failures.
Exit status: 0 when every case held, 1 otherwise; the last line is
"N passed, N failed".
"""
import argparse
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BASE = os.path.join(ROOT, "inputs", "ci.toml")
ENV = dict(os.environ, OMP_NUM_THREADS="1", OMP_PROC_BIND="false", OMP_WAIT_POLICY="passive")

TOKENS = ["0", "-1", "1e309", "-1e309", "nan", "inf", "-inf", "1e-320", "9223372036854775808", '""', '"x"',
          "true", "[]", "[1, 2]", "{}", "{a = 1}", "0x10", "1_000", "1e", "'", '"\\u0000"', "2026-12-18",
          "1e300", "-0.0", "3.4e38", "1e-300", "\"periodic\"", "\"walls\"", "\"float\"", "12345678901234567890"]


def mutate_scene(text, rng):
    lines = text.splitlines()
    for _ in range(rng.randint(1, 3)):
        kind = rng.choice(["drop", "dup", "value", "value", "value", "key", "cut", "garbage", "section"])
        k = rng.randrange(len(lines)) if lines else 0
        if kind == "drop" and lines:
            lines.pop(k)
        elif kind == "dup" and lines:
            lines.insert(k, lines[k])
        elif kind == "value":
            cand = [i for i, l in enumerate(lines) if "=" in l and not l.lstrip().startswith("#")]
            if cand:
                i = rng.choice(cand)
                key = lines[i].split("=", 1)[0]
                lines[i] = f"{key}= {rng.choice(TOKENS)}"
        elif kind == "key":
            cand = [i for i, l in enumerate(lines) if "=" in l and not l.lstrip().startswith("#")]
            if cand:
                i = rng.choice(cand)
                key, val = lines[i].split("=", 1)
                key = list(key.strip()) or ["k"]
                j = rng.randrange(len(key))
                key[j] = rng.choice("abcdefghijklmnopqrstuvwxyzABCXYZ_.")
                lines[i] = "".join(key) + " =" + val
        elif kind == "cut" and lines:
            lines = lines[:k]
        elif kind == "garbage":
            lines.insert(k, "".join(chr(rng.randrange(1, 255)) for _ in range(rng.randint(1, 12))))
        elif kind == "section" and lines:
            lines.insert(k, rng.choice(["[tumbler]", "[species.x]", "[fields]", "[[a]]", "[time", "[output]"]))
    return "\n".join(lines) + "\n"


def classify(rc, out, err, timed_out, names):
    """None when tumbler behaved; else a reason."""
    if timed_out:
        return "hang (timeout)"
    if rc < 0 or rc >= 128:
        return f"killed by signal {-rc if rc < 0 else rc - 128}"
    if rc == 0:
        return None
    if rc in (2, 3):
        if not err.strip():
            return f"exit {rc} with no message"
        if not any(n in err for n in names) and not re.search(r"key '|--\w+|\.h5|\.toml", err):
            return f"exit {rc}, message names nothing: {err.strip()[:200]}"
        return None
    return f"unexpected exit {rc}: {err.strip()[-300:]}"


def call(cmd, timeout):
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout, env=ENV,
                           errors="replace")
        return p.returncode, p.stdout, p.stderr, False
    except subprocess.TimeoutExpired as e:
        return -9, "", "", True


def check_one(tumbler, path):
    """(reason or None, particles or None) for one scene through `check`."""
    rc, out, err, to = call([tumbler, "check", path], 20)
    m = re.search(r"particles: about (\d+)", out)
    return classify(rc, out, err, to, [path, "scene"]), (int(m.group(1)) if m and rc == 0 else None)


def check_batch(tumbler, paths):
    """check_one for each path, from one `tumbler check P1 P2 ...` (one verdict
    line each); a batch that dies, hangs or leaves a verdict out is checked
    again one scene at a time, so the culprit is named."""
    if len(paths) == 1:
        return [check_one(tumbler, paths[0])]
    rc, out, err, to = call([tumbler, "check"] + paths, 20 + 0.05 * len(paths))
    verdicts = []
    if not to and rc in (0, 2):
        blocks = dict(re.findall(r"^== (.*)\n((?:(?!== ).*\n)*)", out, re.M))
        for p in paths:
            v = re.search(r"^check: " + re.escape(p) + r": (OK|refused: (.*))$", blocks.get(p, ""), re.M)
            if not v:
                break
            if v.group(1) == "OK":
                m = re.search(r"particles: about (\d+)", blocks[p])
                verdicts.append((None, int(m.group(1)) if m else None))
            else:
                verdicts.append((classify(2, "", v.group(2), False, [p, "scene"]), None))
    if len(verdicts) != len(paths):
        verdicts = [check_one(tumbler, p) for p in paths]
    return verdicts


def fuzz_scenes(tumbler, n, rng, work, deadline, failures, batch=1, run_fraction=1.0):
    """n mutated scenes through `check` (batch at a time); of those that pass
    with at most 20000 particles, run_fraction also run 20 steps."""
    base = open(BASE).read()
    done = bad = runs = 0
    while done < n and time.time() < deadline:
        paths = [os.path.join(work, f"scene{done + i}.toml") for i in range(min(batch, n - done))]
        for path in paths:
            with open(path, "w", errors="replace") as f:
                f.write(mutate_scene(base, rng))
        for path, (why, particles) in zip(paths, check_batch(tumbler, paths)):
            if why is None and particles is not None and particles <= 20000 and \
                    (run_fraction >= 1 or rng.random() < run_fraction):
                o = path[:-5] + "-run"
                rc, out, err, to = call([tumbler, "run", path, "--max-steps", "20", "--out", o, "--force"], 60)
                why = classify(rc, out, err, to, [path, "scene", "run stopped"])
                shutil.rmtree(o, ignore_errors=True)
                runs += 1
            done += 1
            if why:
                bad += 1
                failures.append((path, why))
            else:
                os.remove(path)
    return done, bad, runs


def fuzz_checkpoints(tumbler, n, rng, work, deadline, failures):
    src = os.path.join(work, "source")
    other = os.path.join(work, "other")
    for out, extra in ((src, []), (other, ["--set", "tumbler.diameter=0.05"])):
        rc, o, e, _ = call([tumbler, "run", BASE, "--max-steps", "200", "--out", out, "--force"] + extra, 120)
        if rc != 0:
            sys.exit(f"fuzz: could not make the source checkpoints: {e}")
    ck = sorted(f for f in os.listdir(src) if f.startswith("checkpoint-"))[-1]
    foreign = sorted(f for f in os.listdir(other) if f.startswith("checkpoint-"))[-1]
    data = open(os.path.join(src, ck), "rb").read()
    done = bad = 0
    for k in range(n):
        if time.time() > deadline:
            break
        kind = rng.choice(["flip", "flip", "flip", "truncate", "foreign", "rename", "zero"])
        run = os.path.join(work, f"ck{k}")
        shutil.rmtree(run, ignore_errors=True)
        shutil.copytree(src, run)
        target = os.path.join(run, ck)
        if kind == "flip":
            b = bytearray(data)
            for _ in range(rng.randint(1, 8)):
                i = rng.randrange(len(b))
                b[i] ^= 1 << rng.randrange(8)
            open(target, "wb").write(bytes(b))
        elif kind == "truncate":
            open(target, "wb").write(data[:rng.randrange(len(data))])
        elif kind == "zero":
            b = bytearray(data)
            i = rng.randrange(len(b))
            b[i:i + rng.randint(1, 4096)] = bytes(min(len(b) - i, 4096))
            open(target, "wb").write(bytes(b[:len(data)]))
        elif kind == "foreign":
            shutil.copy(os.path.join(other, foreign), os.path.join(run, "checkpoint-000000099999.h5"))
        elif kind == "rename":
            os.rename(target, os.path.join(run, "checkpoint-000000077777.h5"))
        which = run if rng.random() < 0.7 else (target if os.path.exists(target) else run)
        rc, out, err, to = call([tumbler, "run", "--restart", which, "--max-steps", "5"], 60)
        why = classify(rc, out, err, to, [run, ".h5"])
        done += 1
        if why:
            bad += 1
            failures.append((run, f"{kind}: {why}"))
        else:
            shutil.rmtree(run, ignore_errors=True)
    return done, bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("tumbler")
    ap.add_argument("--scenes", type=int, default=200)
    ap.add_argument("--checkpoints", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=110)
    ap.add_argument("--work")
    ap.add_argument("--keep-failures")
    ap.add_argument("--batch", type=int, default=1, help="scenes per `tumbler check` call")
    ap.add_argument("--run-fraction", type=float, default=1.0,
                    help="share of the scenes that pass check which also run 20 steps")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    work = a.work or tempfile.mkdtemp(prefix="tumbler-fuzz-")
    os.makedirs(work, exist_ok=True)
    t0 = time.time()
    deadline = t0 + a.time_limit
    failures = []
    # the checkpoint budget first gets its share of the time
    ck_deadline = t0 + a.time_limit * (a.checkpoints / max(1, a.checkpoints + a.scenes / 4))
    nc, bc = fuzz_checkpoints(a.tumbler, a.checkpoints, rng, work, ck_deadline, failures)
    ns, bs, nr = fuzz_scenes(a.tumbler, a.scenes, rng, work, deadline, failures, a.batch, a.run_fraction)
    for path, why in failures:
        print(f"FAIL {path}: {why}")
        if a.keep_failures:
            os.makedirs(a.keep_failures, exist_ok=True)
            dst = os.path.join(a.keep_failures, os.path.basename(path))
            (shutil.copytree if os.path.isdir(path) else shutil.copy)(path, dst)
    print(f"fuzz: {ns} scenes ({bs} failed; {nr} of them also ran), {nc} checkpoints ({bc} failed) in {time.time() - t0:.0f} s, seed {a.seed}")
    print(f"{ns + nc - bs - bc} passed, {bs + bc} failed")
    if not a.work:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
