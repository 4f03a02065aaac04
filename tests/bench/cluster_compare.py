#!/usr/bin/env python3
"""Times two cluster_bench builds against each other and checks they give the same bytes.

    tests/bench/cluster_compare.py OLD_BENCH NEW_BENCH [--rounds 3] [--filter REGEX] [--threads N]

Runs the whole-run benchmarks of both binaries interleaved (old, new, then new, old, ...) so
that a noisy machine slows both alike, and prints per benchmark the median wall time of the
clustering, its process CPU time (all threads) and the new/old ratios. Every run dumps its
tracks JSON and label hash (MSTAMP_BENCH_DUMP); each must equal the old binary's first run,
and a last run of the new binary with another thread count (1, or 2 when timing on 1) must
equal it too. Exits 1 on any difference. `--threads N` caps the threads of the timed runs
(MSTAMP_BENCH_THREADS): on a loaded machine one thread gives the steadiest CPU times.

`--changed` is for a change meant to alter the result (a different summation order, say):
the new binary's runs must then agree with each other at both thread counts instead, and
the differences from the old binary's tracks are summarised (clusters, samples, events, the
largest centre and radius change over the samples both have, matched by cluster id and frame:
meaningful only while the ids still line up, i.e. when the first frame's clusters did not
change). OLD and NEW must be two build trees: each binary loads its own tree's
libmstamp_core.so, so a copied binary runs the library of the tree it was copied from.
"""
import argparse
import filecmp
import json
import os
import statistics
import subprocess
import sys
import tempfile


def run(bench, filt, dump, threads=None):
    env = dict(os.environ, MSTAMP_BENCH_DUMP=dump)
    if threads:
        env["MSTAMP_BENCH_THREADS"] = str(threads)
    out = subprocess.run([bench, "--benchmark_filter=" + filt, "--benchmark_format=json"],
                         env=env, check=True, capture_output=True, text=True).stdout
    return {b["run_name"].split("/")[0]: b for b in json.loads(out)["benchmarks"]}


def same(a, b, names):
    return all(filecmp.cmp(f"{a}.{n}.{ext}", f"{b}.{n}.{ext}", shallow=False)
               for n in names for ext in ("json", "labels"))


def summarise(old_json, new_json):
    """One line on how two tracks files differ."""
    def load(path):
        with open(path) as f:
            t = json.load(f)
        samples = {}
        events = set()
        for c in t["clusters"]:
            for s in c["samples"]:
                samples[(c["id"], s["frame"])] = s
            for key in ("split_from", "merge_into"):
                if c.get(key) is not None:
                    events.add((key, c["id"], c[key]))
        return t["clusters"], samples, events
    oc, os_, oe = load(old_json)
    nc, ns, ne = load(new_json)
    both = os_.keys() & ns.keys()
    dc = max((max(abs(a - b) for a, b in zip(os_[k]["center"], ns[k]["center"]))
              for k in both), default=0.0)
    dr = max((abs(os_[k]["radius"] - ns[k]["radius"]) for k in both), default=0.0)
    return (f"clusters {len(oc)} -> {len(nc)}, samples {len(os_)} -> {len(ns)} "
            f"({len(both)} in both), events {len(oe)} -> {len(ne)} ({len(oe & ne)} in both), "
            f"largest change over common samples: centre {dc:.3g}, radius {dr:.3g}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--filter", default="BM_Cluster(WaterFish|ButterflyShirt)")
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--changed", action="store_true",
                   help="the result is meant to change: check the new runs agree instead")
    args = p.parse_args()
    names = {"BM_ClusterWaterFish": "water_fish", "BM_ClusterButterflyShirt": "butterfly_shirt"}
    work = tempfile.mkdtemp(prefix="cluster_compare.")
    ref = os.path.join(work, "ref")
    new_ref = os.path.join(work, "new_ref")
    times = {"old": {}, "new": {}}
    ok = True
    for r in range(args.rounds):
        for tag in (("old", "new") if r % 2 == 0 else ("new", "old")):
            if tag == "old" and r == 0:
                dump = ref
            elif tag == "new" and r == 0 and args.changed:
                dump = new_ref
            else:
                dump = os.path.join(work, tag)
            results = run(getattr(args, tag), args.filter, dump, args.threads)
            for name, b in results.items():
                times[tag].setdefault(name, []).append(
                    (b["real_time"], b["cluster_cpu_s"], b["first_frame_s"], b["tracking_s"]))
            if dump not in (ref, new_ref):
                ran = [names[n] for n in results]
                expected = new_ref if (args.changed and tag == "new") else ref
                if not same(expected, dump, ran):
                    print(f"round {r}: {tag} differs from its first run's output")
                    ok = False
            print(f"round {r} {tag}: " + ", ".join(
                f"{n} {b['real_time']:.3f} s" for n, b in results.items()), flush=True)
    other = 2 if args.threads == 1 else 1
    results = run(args.new, args.filter, os.path.join(work, "other"), other)
    if not same(new_ref if args.changed else ref, os.path.join(work, "other"),
                [names[n] for n in results]):
        print(f"new binary with {other} thread(s) differs from its own output")
        ok = False
    if args.changed:
        for n in results:
            print(f"{names[n]}: " + summarise(f"{ref}.{names[n]}.json",
                                              f"{new_ref}.{names[n]}.json"))
    for name in times["old"]:
        o = [statistics.median(x) for x in zip(*times["old"][name])]
        n = [statistics.median(x) for x in zip(*times["new"][name])]
        print(f"{name}: wall {o[0]:.3f} -> {n[0]:.3f} s ({n[0] / o[0]:.2f}x), "
              f"cpu {o[1]:.3f} -> {n[1]:.3f} s ({n[1] / o[1]:.2f}x), "
              f"first frame {o[2]:.3f} -> {n[2]:.3f} s, tracking {o[3]:.3f} -> {n[3]:.3f} s "
              f"(medians of {args.rounds})")
    what = "new outputs agree" if args.changed else "outputs identical"
    print(f"{what} (threads {args.threads or 'all'}, and new with {other})"
          if ok else "OUTPUTS DIFFER")
    for f in os.listdir(work):
        os.remove(os.path.join(work, f))
    os.rmdir(work)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
