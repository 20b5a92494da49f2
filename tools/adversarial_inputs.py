#!/usr/bin/env python3
"""Adversarial inputs against a build: extreme but well-formed values, special files, crowds over
the device's limits, damaged models and the command line's smaller traps (docs/input_ranges.md,
docs/hardening.md), then every file of tests/bad_inputs/ through the command that reads it.

Each case runs under /usr/bin/time -v with a 60 s limit and is a clean refusal when it exits with
the expected code (2 bad input, 1 runtime failure such as an unwritable folder; 0 for the cases
that must complete), its output matches the case's pattern (which names the file, field or flag),
it wrote nothing at its output path, and it ended within --bound seconds. A signal is a crash, the
60 s limit a hang. The viewer's case runs on an Xvfb server started once beforehand (skipped
without Xvfb), so its time is the viewer's own. Prints one row per category (cases, clean refusals, crashes, hangs, slow, max
time and RSS) and every case that was not clean; exits 1 if there was one.

Usage: tools/adversarial_inputs.py [--cli build/crowdsynth] [--scratch DIR] [--bound 1.0]
       [--only CATEGORY...] [--verbose]
Run from anywhere; the mocap under ../shared is not needed.
"""
import argparse
import json
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "tests", "data")
BAD = os.path.join(ROOT, "tests", "bad_inputs")
HANG_S = 60


class Case:
    def __init__(self, category, name, args, code, pattern, out=None, shell=False, env=None):
        self.category, self.name, self.args, self.code = category, name, args, code
        self.pattern, self.out, self.shell, self.env = pattern, out, shell, env


def write(path, text, mode="w"):
    with open(path, mode) as f:
        f.write(text)
    return path


def bvh_with(scratch, name, old, new):
    text = open(os.path.join(DATA, "synthetic_walk.bvh")).read()
    assert old in text, old
    return write(os.path.join(scratch, name), text.replace(old, new, 1))


def frame_time_line():
    for line in open(os.path.join(DATA, "synthetic_walk.bvh")):
        if line.strip().lower().startswith("frame time"):
            return line.rstrip("\n")
    raise RuntimeError("synthetic_walk.bvh has no Frame Time line")


def lut_flips(scratch, count, seed=18):
    """`count` copies of the default model with one random byte of its LUT data changed."""
    base = open(os.path.join(ROOT, "assets", "default_model.csm"), "rb").read()
    pos, sections = 20 if struct.unpack_from("<I", base, 8)[0] >= 2 else 16, {}
    for _ in range(struct.unpack_from("<I", base, 12)[0]):
        tag, _, size = struct.unpack_from("<4sIQ", base, pos)
        sections[tag.decode("latin-1")] = (pos + 16, size)
        pos = (pos + 16 + size + 3) // 4 * 4
    start, size = sections["LUTS"]
    rng = random.Random(seed)
    files = []
    for k in range(count):
        b = bytearray(base)
        at = start + 16 + rng.randrange(size - 16)  # past resolution, extent, amplitude, period
        b[at] ^= 1 << rng.randrange(8)
        files.append(write(os.path.join(scratch, "lut_flip_%03d.csm" % k), bytes(b), "wb"))
    return files


def cases(cli, s, display):
    c = []
    add = c.append
    fifo = os.path.join(s, "input.fifo")
    os.mkfifo(fifo)
    os.mkdir(os.path.join(s, "a_folder.json"))
    out = lambda name: os.path.join(s, "out", name)  # noqa: E731
    os.mkdir(os.path.join(s, "out"))

    # 1. Tiny and denormal BVH frame times.
    ft = frame_time_line()
    for v in ["1e-320", "1e-310", "1e-300", "1e-10", "0.00009"]:
        f = bvh_with(s, "frame_time_%s.bvh" % v, ft, "Frame Time: " + v)
        add(Case("1 frame time", v, [cli, "render", "--bvh", f, "--frames", "5", "--out", out("ft" + v)], 2,
                 re.escape(f) + r":\d+: Frame Time must be in \[0.0001, 10\]", out("ft" + v)))

    # 2. Crowds over the device's limits, on every path that builds one.
    walk = os.path.join(DATA, "synthetic_walk.bvh")
    model = os.path.join(ROOT, "assets", "default_model.csm")
    stadium = os.path.join(ROOT, "assets", "scenes", "stadium.json")
    crowd = [
        ("render --styles 200000", ["render", "--styles", "angry", "--count", "200000"], "--count 200000: at most"),
        ("render --styles 116509", ["render", "--styles", "angry", "--count", "116509"], "--count 116509: at most 116508"),
        ("render --bvh 200000", ["render", "--bvh", walk, "--count", "200000"], "--count 200000: at most"),
        ("render --model 200000", ["render", "--model", model, "--count", "200000"], "--count 200000: at most"),
        ("render scene 200000", ["render", "--count", "200000"], "--count 200000: "),
        ("render scene 116509", ["render", "--scene", stadium, "--count", "116509"], "--count 116509: "),
        ("render --animation cpu", ["render", "--scene", stadium, "--count", "200000", "--animation", "cpu"], "--count 200000: "),
        ("simulate --out", ["simulate", "--scene", stadium, "--count", "200000", "--seconds", "0.1", "--out", out("sim.bin")],
         "--count 200000: "),
        ("simulate --animation gpu", ["simulate", "--scene", stadium, "--count", "200000", "--animation", "gpu",
                                      "--seconds", "0.1"], "--count 200000: "),
        ("bench cpu", ["bench", "--pipeline", "cpu", "--counts", "200000", "--frames", "5"], "--counts 200000: at most"),
        ("bench gpu", ["bench", "--counts", "1000,200000", "--frames", "5", "--no-ceilings"], "--counts 200000: "),
    ]
    for name, args, pattern in crowd:
        o = out("crowd_" + re.sub(r"\W", "_", name))
        extra = ["--frames", "1", "--out", o] if args[0] == "render" else []
        add(Case("2 crowd limits", name, [cli] + args + extra, 2, re.escape(pattern), o if extra else None))
    if display:
        add(Case("2 crowd limits", "view", [cli, "view", "--scene", stadium, "--count", "200000", "--frames", "2"], 2,
                 re.escape("--count 200000: "), env={"DISPLAY": display}))

    # 3. Unbounded or blocking reads: devices, FIFOs, folders, /proc.
    reads = [
        ("simulate --scene /dev/zero", ["simulate", "--scene", "/dev/zero"], "/dev/zero: the scene file is a character device"),
        ("learn --config /dev/zero", ["learn", "--config", "/dev/zero", "--out", out("dev.csm")], "/dev/zero: the learner config is a character device"),
        ("render --model /dev/zero", ["render", "--model", "/dev/zero", "--frames", "1", "--out", out("devm")], "/dev/zero: the model file is a character device"),
        ("render --bvh /dev/zero", ["render", "--bvh", "/dev/zero", "--frames", "1", "--out", out("devb")], "/dev/zero: the BVH file is a character device"),
        ("render --state /dev/zero", ["render", "--state", "/dev/zero", "--out", out("devs")], "/dev/zero: the state file is a character device"),
        ("view --script /dev/zero", ["view", "--script", "/dev/zero"], "/dev/zero: the script is a character device"),
        ("simulate --scene FIFO", ["simulate", "--scene", fifo], re.escape(fifo) + ": the scene file is a FIFO"),
        ("learn --config FIFO", ["learn", "--config", fifo, "--out", out("fifo.csm")], re.escape(fifo) + ": the learner config is a FIFO"),
        ("render --state FIFO", ["render", "--state", fifo, "--out", out("fifos")], re.escape(fifo) + ": the state file is a FIFO"),
        ("render --bvh FIFO", ["render", "--bvh", fifo, "--frames", "1", "--out", out("fifob")], re.escape(fifo) + ": the BVH file is a FIFO"),
        ("learn --add-style /dev/zero", ["learn", "--add-style", "mine=/dev/zero", "--out", out("adddev.csm")],
         "/dev/zero: the BVH file is a character device"),
        ("learn --add-style FIFO", ["learn", "--add-style", "mine=" + fifo, "--out", out("addfifo.csm")],
         re.escape(fifo) + ": the BVH file is a FIFO"),
        ("scene character /dev/zero", ["simulate", "--scene", os.path.join(DATA, "character_device_scene.json")],
         r"groups\[0\]\.character: /dev/zero: the character file is a character device"),
        ("simulate --scene folder", ["simulate", "--scene", os.path.join(s, "a_folder.json")], r"--scene: file is actually a directory: .*a_folder\.json"),
        ("render --bvh /proc/self/status", ["render", "--bvh", "/proc/self/status", "--frames", "1", "--out", out("proc")],
         "/proc/self/status:1: expected HIERARCHY"),
        ("learn joint map folder", ["learn", "--config", os.path.join(DATA, "learn_map_folder.json"), "--mocap", DATA,
                                    "--out", out("mapdir.csm")], "the joint map is a folder"),
    ]
    # A glTF character whose external buffer is the FIFO (the loader's own reader blocked on it).
    gltf = json.load(open(os.path.join(BAD, "character", "tiny_legs.gltf")))
    gltf["buffers"][0]["uri"] = "input.fifo"
    write(os.path.join(s, "fifo_buffer.gltf"), json.dumps(gltf))
    character = json.load(open(os.path.join(BAD, "character", "scale_zero.json")))
    character.update(scale=1, gltf="fifo_buffer.gltf")
    write(os.path.join(s, "fifo_buffer_character.json"), json.dumps(character))
    reads.append(("glTF buffer FIFO", ["simulate", "--scene", write(
        os.path.join(s, "fifo_buffer_scene.json"),
        '{"duration": 2, "groups": [{"count": 2, "style": "straight", "character": "%s", '
        '"placement": {"pattern": "line", "from": [0, 0], "to": [2, 0]}}]}' % os.path.join(s, "fifo_buffer_character.json"))],
        "input.fifo: the file the glTF names is a FIFO"))
    manifest = os.path.join(s, "resume_fifo")
    os.mkdir(manifest)
    os.mkfifo(os.path.join(manifest, "render.json"))
    reads.append(("--resume manifest FIFO", ["render", "--bvh", walk, "--frames", "2", "--out", manifest, "--resume"],
                  "cannot resume: .*render.json: the render manifest is a FIFO"))
    for name, args, pattern in reads:
        o = next((a for a in args if a.startswith(os.path.join(s, "out"))), None)
        add(Case("3 special files", name, [cli] + args, 2, pattern, o, env={"DISPLAY": ""}))

    # 4. NaN and infinite floating-point flags.
    for name, args in [("render --fps nan", ["render", "--fps", "nan", "--frames", "1", "--out", out("nan")]),
                       ("render --fps inf", ["render", "--fps", "inf", "--frames", "1", "--out", out("inf")]),
                       ("export-bvh --fps nan", ["export-bvh", "--fps", "nan", "--out", out("nan.bvh")]),
                       ("export-gltf --fps nan", ["export-gltf", "--fps", "nan", "--out", out("nan.glb")]),
                       ("simulate --fps nan", ["simulate", "--fps", "nan", "--out", out("nan.bin")]),
                       ("simulate --seconds nan", ["simulate", "--seconds", "nan"])]:
        flag = args[1]
        add(Case("4 NaN flags", name, [cli] + args, 2, re.escape(flag) + ": value (nan|inf) not a finite number",
                 args[-1] if args[-2] == "--out" else None))

    # 5. Scene numbers that underflow a float, and the other range files (tests/bad_inputs/scene/range_*).
    for f in ["nav_sigma_underflow.json", "nav_cell_size_underflow.json", "range_duration_underflow.json"]:
        add(Case("5 float underflow", f, [cli, "simulate", "--scene", os.path.join(BAD, "scene", f)], 2,
                 re.escape(f) + r": [a-z_.]+: is too small for a 32-bit float"))
    add(Case("5 float underflow", "character scale 1e-46", [cli, "simulate", "--scene", write(
        os.path.join(s, "tiny_scale_scene.json"),
        '{"duration": 2, "groups": [{"count": 2, "style": "straight", "character": "%s", '
        '"placement": {"pattern": "line", "from": [0, 0], "to": [2, 0]}}]}' %
        os.path.join(BAD, "character", "scale_underflows.json"))], 2, r"scale_underflows\.json: scale: expected a number in \[0.0001, 100\]"))

    # 6. A hand End Site pointing back along the forearm.
    add(Case("6 folded limb", "render --bvh", [cli, "render", "--bvh", os.path.join(DATA, "hand_folds_back.bvh"), "--frames", "1",
                                                "--out", out("fold")], 2, r"hand_folds_back\.bvh: ", out("fold")))

    # 7. The model's oscillator dt, and the other oscillator values.
    for f in ["oscillator_dt_tiny.csm", "oscillator_dt_denormal.csm", "oscillator_lambda_huge.csm", "oscillator_unstable.csm"]:
        add(Case("7 oscillator values", f, [cli, "export-bvh", "--model", os.path.join(BAD, "model", f), "--seconds", "0.3",
                                            "--out", out(f + ".bvh")], 2, re.escape(f) + ": oscillator", out(f + ".bvh")))

    # 8. An End Site with a child, on every command that loads a model.
    m = os.path.join(BAD, "model", "joint_end_site_with_child.csm")
    for name, args in [("render", ["render", "--model", m, "--frames", "1", "--out", out("es_r")]),
                       ("simulate", ["simulate", "--model", m, "--seconds", "0.1"]),
                       ("export-bvh", ["export-bvh", "--model", m, "--out", out("es.bvh")]),
                       ("export-gltf", ["export-gltf", "--model", m, "--out", out("es.glb")])]:
        add(Case("8 End Site child", name, [cli] + args, 2, r"joint_end_site_with_child\.csm: .*is an End Site but has children",
                 args[-1] if args[-2] == "--out" else None))

    # 9. Repeated JSON keys.
    for name, args, pattern in [
            ("scene", ["simulate", "--scene", os.path.join(BAD, "scene", "duplicate_key.json")], "duplicate key 'count'"),
            ("scene top", ["simulate", "--scene", os.path.join(BAD, "scene", "duplicate_top_key.json")], "duplicate key 'duration'"),
            ("learner config", ["learn", "--config", os.path.join(BAD, "learn", "duplicate_key.json"), "--mocap",
                                os.path.join(BAD, "learn"), "--out", out("dup.csm")], "duplicate key 'sources'"),
            ("character file", ["simulate", "--scene", write(
                os.path.join(s, "dup_character_scene.json"),
                '{"duration": 2, "groups": [{"count": 2, "style": "straight", "character": "%s", '
                '"placement": {"pattern": "line", "from": [0, 0], "to": [2, 0]}}]}' %
                os.path.join(BAD, "character", "duplicate_key.json"))], "duplicate key 'pelvis'")]:
        add(Case("9 duplicate keys", name, [cli] + args, 2, re.escape(pattern), args[-1] if args[-2] == "--out" else None))

    # 10. BVH MOTION rows and values.
    for f in ["row_short_then_long.bvh", "row_last_too_long.bvh", "value_float_max.bvh", "value_negative_huge.bvh",
              "offset_huge.bvh"]:
        add(Case("10 BVH rows, values", f, [cli, "render", "--bvh", os.path.join(BAD, "bvh", f), "--frames", "1",
                                            "--out", out(f)], 2, re.escape(f) + r":\d+: ", out(f)))

    # 11. Model integrity: single-bit flips in the default model's LUT data.
    for f in lut_flips(s, 200):
        add(Case("11 model integrity", os.path.basename(f), [cli, "export-bvh", "--model", f, "--seconds", "0.1",
                                                            "--out", out(os.path.basename(f) + ".bvh")], 2,
                 re.escape(os.path.basename(f)) + r": section \d \(LUTS\): checksum mismatch", out(os.path.basename(f) + ".bvh")))

    # 12. The smaller ones.
    small = [
        ("--out ''", [cli, "render", "--out", "", "--frames", "1"], 2, "--out: must not be empty", None),
        ("--video ''", [cli, "render", "--video", "", "--frames", "1"], 2, "--video: must not be empty", None),
        ("--width 320.5", [cli, "render", "--width", "320.5", "--out", out("w")], 2, r"--width: value 320\.5 is not an integer", out("w")),
        ("--seed -1", [cli, "render", "--seed", "-1", "--out", out("s1")], 2, "--seed: value -1 is not an unsigned integer", out("s1")),
        ("--seed 2^64", [cli, "render", "--seed", "18446744073709551616", "--out", out("s2")], 2,
         "--seed: value 18446744073709551616 not in range", out("s2")),
        ("--styles ''", [cli, "render", "--styles", "", "--frames", "1", "--out", out("st1")], 2, "--styles: ", out("st1")),
        ("--styles ,,,", [cli, "render", "--styles", ",,,", "--frames", "1", "--out", out("st2")], 2,
         "--styles: has an empty entry", out("st2")),
        ("simulate --out /proc/x", [cli, "simulate", "--seconds", "0.2", "--out", "/proc/crowdsynth_x"], 1,
         "--out: cannot write /proc/crowdsynth_x: /proc: ", None),
        ("render --out /proc/x", [cli, "render", "--frames", "1", "--out", "/proc/crowdsynth_x"], 1,
         "cannot create output folder /proc/crowdsynth_x: /proc: ", None),
        ("learn --out /proc/x", [cli, "learn", "--config", os.path.join(DATA, "learn_smoke.json"), "--mocap", DATA,
                                 "--out", "/proc/crowdsynth_x.csm"], 1, "--out: cannot write to /proc", None),
        ("export-bvh --out /proc/x", [cli, "export-bvh", "--out", "/proc/crowdsynth_x.bvh"], 1, "--out: cannot write /proc/", None),
        ("export-gltf --out /proc/x", [cli, "export-gltf", "--out", "/proc/crowdsynth_x.glb"], 1, "--out: cannot write /proc/", None),
        ("bench --out /proc/x", [cli, "bench", "--pipeline", "cpu", "--counts", "10", "--frames", "3", "--warmup", "1",
                                 "--out", "/proc/crowdsynth_x"], 1, "--out: cannot create /proc/crowdsynth_x: /proc: ", None),
        ("simulate --metrics /proc/x", [cli, "simulate", "--seconds", "0.2", "--metrics", "/proc/crowdsynth_x.json"], 1,
         "--metrics: cannot write /proc/", None),
    ]
    for name, args, code, pattern, o in small:
        add(Case("12 smaller ones", name, args, code, pattern, o))
    if subprocess.run(["unshare", "-rm", "true"], capture_output=True).returncode == 0:
        disk = os.path.join(ROOT, "tests", "app", "small_disk.sh")
        for name, mode, file, args, pattern in [
                ("export-bvh full disk", "full", "walk.bvh", [cli, "export-bvh", "--seconds", "4"], "No space left on device"),
                ("export-gltf full disk", "full", "walk.glb", [cli, "export-gltf", "--seconds", "2"], "No space left on device"),
                ("simulate --out read-only", "ro", "state.bin", [cli, "simulate", "--seconds", "0.2"], "Read-only file system")]:
            add(Case("12 smaller ones", name, [disk, mode, "1", pattern, file, "--"] + args, 0, "ok: exit 1"))
    # A stale temporary and a closed stderr: these complete (exit 0).
    resume = out("resume")
    add(Case("12 smaller ones", "--resume removes render.json.tmp",
             "mkdir -p %s && %s render --bvh %s --frames 2 --width 32 --height 32 --out %s >/dev/null 2>&1 && "
             "echo stale > %s/render.json.tmp && %s render --bvh %s --frames 3 --width 32 --height 32 --out %s --resume "
             "&& ! test -e %s/render.json.tmp && echo stale gone" % (resume, cli, walk, resume, resume, cli, walk, resume, resume),
             0, "stale gone", shell=True))
    add(Case("12 smaller ones", "stderr reader closed",
             "%s render --bvh %s --frames 3 --width 32 --height 32 --out %s 2>&1 | head -n 1 >/dev/null; "
             "echo exit ${PIPESTATUS[0]}" % (cli, walk, out("pipe")), 0, "exit 0", shell=True))
    return c


def corpus_cases(cli, s):
    """Every file of tests/bad_inputs/ through the command that reads it (exit 2, the file named)."""
    c = []
    out = os.path.join(s, "out", "corpus")

    def expected(fmt):
        path = os.path.join(BAD, fmt, "EXPECTED.txt")
        return [line.split("\t") for line in open(path) if line.strip() and not line.startswith("#")]

    for row in expected("scene"):
        f = os.path.join(BAD, "scene", row[0])
        c.append(Case("corpus scene", row[0], [cli, "simulate", "--scene", f, "--seconds", "0.1"], 2, re.escape(row[0])))
    for row in expected("bvh"):
        f = os.path.join(BAD, "bvh", row[0])
        c.append(Case("corpus bvh", row[0], [cli, "render", "--bvh", f, "--frames", "1", "--out", out], 2,
                      re.escape(row[0]) + ":", out))
    for row in expected("model"):
        f = os.path.join(BAD, "model", row[0])
        c.append(Case("corpus model", row[0], [cli, "render", "--model", f, "--frames", "1", "--out", out], 2,
                      re.escape(row[0]), out))
    for row in expected("state"):
        f = os.path.join(BAD, "state", row[0])
        c.append(Case("corpus state", row[0], [cli, "render", "--state", f, "--out", out], 2, re.escape(row[0]), out))
    for row in expected("learn"):
        f = os.path.join(BAD, "learn", row[0])
        c.append(Case("corpus learn", row[0], [cli, "learn", "--config", f, "--mocap", os.path.join(BAD, "learn"),
                                               "--out", os.path.join(s, "out", "corpus.csm")], 2, re.escape(row[1]),
                      os.path.join(s, "out", "corpus.csm")))
    for row in expected("view_script"):
        f = os.path.join(BAD, "view_script", row[0])
        c.append(Case("corpus view_script", row[0], [cli, "view", "--script", f, "--frames", "100"], 2,
                      re.escape(row[0]), env={"DISPLAY": ""}))
    return c


def run(case, bound):
    env = dict(os.environ)
    env.update(case.env or {})
    timing = tempfile.NamedTemporaryFile(prefix="adversarial_time_", delete=False)
    timing.close()
    cmd = ["/usr/bin/time", "-v", "-o", timing.name]
    cmd += ["bash", "-c", case.args] if case.shell else case.args
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, errors="replace", timeout=HANG_S, env=env,
                           stdin=subprocess.DEVNULL)
        hang, rc, output = False, p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired as e:
        hang, rc, output = True, None, (e.stdout or b"").decode(errors="replace") + (e.stderr or b"").decode(errors="replace")
    t = open(timing.name).read()
    os.unlink(timing.name)
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)", t)
    seconds = (int(wall.group(1) or 0) * 3600 + int(wall.group(2)) * 60 + float(wall.group(3))) if wall else HANG_S
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", t)
    signal = re.search(r"Command terminated by signal (\d+)", t)
    crash = signal is not None or (rc is not None and rc >= 128)
    problems = []
    if hang:
        problems.append("hang (over %d s)" % HANG_S)
    elif crash:
        problems.append("crash (%s)" % (("signal " + signal.group(1)) if signal else "exit %d" % rc))
    else:
        if rc != case.code:
            problems.append("exit %d, expected %d" % (rc, case.code))
        if not re.search(case.pattern, output):
            problems.append("output does not match /%s/" % case.pattern)
        if case.out and case.code != 0 and os.path.exists(case.out):
            problems.append("left %s behind" % case.out)
        if seconds > bound and case.code != 0:
            problems.append("slow (%.2f s)" % seconds)
    if case.out and case.code != 0 and os.path.isdir(case.out):
        shutil.rmtree(case.out, ignore_errors=True)
    return {"hang": hang, "crash": crash, "seconds": seconds, "rss_kb": int(rss.group(1)) if rss else 0,
            "problems": problems, "output": output.strip().splitlines()[-1:] if output.strip() else []}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cli", default=os.path.join(ROOT, "build", "crowdsynth"))
    ap.add_argument("--scratch", default=None)
    ap.add_argument("--bound", type=float, default=1.0, help="seconds a refusal may take")
    ap.add_argument("--only", nargs="*", default=None, help="categories starting with these words")
    ap.add_argument("--verbose", action="store_true")
    a = ap.parse_args()
    cli = os.path.abspath(a.cli)
    scratch = a.scratch or tempfile.mkdtemp(prefix="crowdsynth_adversarial_")
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    xvfb, display = None, None
    if shutil.which("Xvfb"):
        display = ":%d" % (40 + os.getpid() % 50)
        xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "640x480x24", "-nolisten", "tcp"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.0)
        if xvfb.poll() is not None:
            xvfb, display = None, None
    try:
        return run_all(a, cli, scratch, display)
    finally:
        if xvfb:
            xvfb.terminate()
            xvfb.wait()
        shutil.rmtree(scratch, ignore_errors=True)


def run_all(a, cli, scratch, display):
    all_cases = cases(cli, scratch, display) + corpus_cases(cli, scratch)
    if a.only:
        all_cases = [k for k in all_cases if any(k.category.startswith(o) for o in a.only)]
    rows, bad = {}, []
    for k in all_cases:
        r = run(k, a.bound)
        row = rows.setdefault(k.category, {"cases": 0, "clean": 0, "crashes": 0, "hangs": 0, "slow": 0, "time": 0.0, "rss": 0})
        row["cases"] += 1
        row["clean"] += not r["problems"]
        row["crashes"] += r["crash"]
        row["hangs"] += r["hang"]
        row["slow"] += any(p.startswith("slow") for p in r["problems"])
        row["time"] = max(row["time"], r["seconds"])
        row["rss"] = max(row["rss"], r["rss_kb"])
        if r["problems"]:
            bad.append((k, r))
        if a.verbose:
            print("%-22s %-40s %5.2f s %7d KB %s" % (k.category, k.name[:40], r["seconds"], r["rss_kb"],
                                                    "; ".join(r["problems"]) or "ok"), flush=True)
    print("| category | cases | clean refusals | crashes | hangs | over %g s | max time s | max RSS MB |" % a.bound)
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    total = {"cases": 0, "clean": 0, "crashes": 0, "hangs": 0, "slow": 0, "time": 0.0, "rss": 0}
    for name, row in rows.items():
        print("| %s | %d | %d | %d | %d | %d | %.2f | %.0f |" % (name, row["cases"], row["clean"], row["crashes"],
                                                                   row["hangs"], row["slow"], row["time"], row["rss"] / 1024))
        for key in ("cases", "clean", "crashes", "hangs", "slow"):
            total[key] += row[key]
        total["time"] = max(total["time"], row["time"])
        total["rss"] = max(total["rss"], row["rss"])
    print("| all | %d | %d | %d | %d | %d | %.2f | %.0f |" % (total["cases"], total["clean"], total["crashes"], total["hangs"],
                                                              total["slow"], total["time"], total["rss"] / 1024))
    for k, r in bad:
        print("NOT CLEAN: %s / %s: %s; last line: %s" % (k.category, k.name, "; ".join(r["problems"]),
                                                         " ".join(r["output"])[:300]))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
