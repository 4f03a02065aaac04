#!/usr/bin/env python3
"""Adaptive sampling against fixed samples per pixel at equal error, on one frame of a shot.

usage: adaptive_vs_fixed.py BUILD SCENE FRAME [--resolution WxH] [--clamp C] [--reference-spp N]
                            [--fixed 8,16,32,64] [--max-spp 256] [--targets 0.4,0.2,0.1]

Renders a reference with another seed (so its noise is independent of the runs measured) at
--reference-spp, then the frame at each fixed spp and with each noise target (adaptive, up to
--max-spp), interleaved, and for each run its render time (the frame's render.json sidecar)
and RMSE against the reference over R, G, B clamped to [0, 1] (what a display shows; oiiotool
--diff). The fixed runs give time as a power law of RMSE (least squares in log-log); each
adaptive run is then set against the fixed time that law gives at its RMSE: the ratio is the
time adaptive sampling takes at equal error. --clamp sets render.clamp in every render
(reference included), so that sun fireflies through water converge at all.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile


def run(cmd, ok=(0,)):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode not in ok:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stdout}")
    return r.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("scene")
    ap.add_argument("frame", type=int)
    ap.add_argument("--resolution", default="240x135")
    ap.add_argument("--clamp", type=float, default=0.0)
    ap.add_argument("--reference-spp", type=int, default=1024)
    ap.add_argument("--fixed", default="8,16,32,64")
    ap.add_argument("--max-spp", type=int, default=256)
    ap.add_argument("--targets", default="0.4,0.2,0.1")
    ap.add_argument("--repeat", type=int, default=1)
    a = ap.parse_args()
    mstamp = os.path.join(a.build, "tools", "mstamp")
    work = tempfile.mkdtemp(prefix="mstamp_adaptive_")
    base_set = ["--set", "/render/aovs=[\"spp\"]", "--set", f"/render/clamp={a.clamp}"]

    def prepare(seed):
        cache = os.path.join(work, f"cache{seed}")
        s = base_set + ["--set", f"/render/seed={seed}"]
        run([mstamp, "prepare", a.scene, *s, "--out", cache])
        return s, cache

    def render(seed_set, extra, name):
        s, cache = seed_set
        out = os.path.join(work, name)
        run([mstamp, "render", a.scene, *s, "--from", cache, "--frames", f"{a.frame}-{a.frame}",
             "--resolution", a.resolution, "--out", out, *extra])
        exr = [f for f in os.listdir(out) if f.endswith(".exr")][0]
        stats = json.load(open(os.path.join(out, exr.replace(".exr", ".render.json"))))
        info = run([mstamp, "info", os.path.join(out, exr)])
        spp = float(extra[extra.index("--spp") + 1])
        for line in info.splitlines():
            if "mstamp:mean_spp" in line:
                spp = float(line.split()[-1])
        clamped = os.path.join(work, name + ".clamped.exr")
        run(["oiiotool", os.path.join(out, exr), "--ch", "R,G,B", "--clamp:min=0:max=1", "-o", clamped])
        return clamped, stats["seconds"]["render"], spp

    measured, reference = prepare(1), prepare(7)
    ref, ref_seconds, _ = render(reference, ["--spp", str(a.reference_spp)], "reference")
    print(f"reference: {a.reference_spp} spp, seed 7, {ref_seconds:.1f} s")

    def rmse(img):
        out = run(["oiiotool", ref, img, "--diff"], ok=(0, 1, 2))  # 1, 2: over its thresholds
        for line in out.splitlines():
            if "RMS error" in line:
                return float(line.split("=")[1])
        return 0.0  # identical

    runs = [("fixed", int(n)) for n in a.fixed.split(",")] + [("adaptive", float(t)) for t in a.targets.split(",")]
    results = {r: [] for r in runs}
    for rep in range(a.repeat):
        for kind, v in runs:
            extra = ["--spp", str(v)] if kind == "fixed" else ["--spp", str(a.max_spp), "--noise-target", str(v)]
            img, sec, spp = render(measured, extra, f"{kind}_{v}_{rep}")
            results[(kind, v)].append((sec, rmse(img), spp))

    def median(xs):
        xs = sorted(xs)
        return xs[len(xs) // 2] if len(xs) % 2 else 0.5 * (xs[len(xs) // 2 - 1] + xs[len(xs) // 2])

    def fit(points):
        """log y = c + k log e, least squares."""
        xs = [math.log(e) for e, _ in points]
        ys = [math.log(y) for _, y in points]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        k = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        return my - k * mx, k

    fixed_runs = [r for r in runs if r[0] == "fixed"]
    ct, kt = fit([(results[r][0][1], median([s for s, _, _ in results[r]])) for r in fixed_runs])
    cs, ks = fit([(results[r][0][1], results[r][0][2]) for r in fixed_runs])
    for (kind, v) in runs:
        t = median([s for s, _, _ in results[(kind, v)]])
        e, spp = results[(kind, v)][0][1], results[(kind, v)][0][2]
        line = f"{kind:8s} {v:>6}: {spp:7.2f} spp, render {t:6.2f} s, RMSE {e:.5f}"
        if kind == "adaptive":
            fixed_t, fixed_spp = math.exp(ct + kt * math.log(e)), math.exp(cs + ks * math.log(e))
            line += (f"; fixed at this RMSE: {fixed_spp:7.2f} spp, {fixed_t:6.2f} s -> "
                     f"ratio {spp / fixed_spp:.2f} in samples, {t / fixed_t:.2f} in time")
        print(line)
    print(f"fixed: spp ~ RMSE^{ks:.2f}, time ~ RMSE^{kt:.2f} (ideal Monte Carlo: -2)")
    print(f"work files in {work}")


if __name__ == "__main__":
    main()
