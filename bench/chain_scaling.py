#!/usr/bin/env python3
"""How nsprc's cost grows with the size of a network: `nsprc bench` on the N-joint SNS chain
(models/sns_chain, 7 N states) for several N, in one run, with the fitted growth exponents.

    bench/chain_scaling.py [--joints 1,2,4,8,16] [--bruteforce-up-to 4] [--out DIR]

Writes DIR/scaling.csv, DIR/scaling.png (log-log) and prints a Markdown table for the README.
Each N runs `nsprc bench sns-chain-N --phases 20`: one period (events only), the analytical iPRC
end to end (the cycle from the network's predicted start, then the adjoint) and, up to
--bruteforce-up-to joints, the brute force at the same 20 phases.
"""

import argparse
import csv
import json
import math
import pathlib
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def bench(nsprc, joints, runs, bruteforce, out):
    folder = out / f"chain-{joints}"
    if folder.exists():
        shutil.rmtree(folder)
    command = [str(nsprc), "bench", f"sns-chain-{joints}", "--phases", "20", "--runs", str(runs),
               "--out", str(folder)]
    if not bruteforce:
        command.append("--no-bruteforce")
    print("$", " ".join(command), flush=True)
    subprocess.run(command, check=True)
    return json.loads((folder / "bench.json").read_text())


def exponent(points):
    """Least-squares slope of log(seconds) against log(joints)."""
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(s) for _, s in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def plot(rows, out):
    data = out / "scaling.dat"
    with data.open("w") as f:
        for r in rows:
            f.write(f"{r['joints']} {r['period_s']} {r['iprc_s']} {r['cycle_s']} "
                    f"{r['bruteforce_s'] or 'NaN'}\n")
    first = rows[0]
    script = f"""
set terminal pngcairo size 760,520 font ",11"
set output "{out / 'scaling.png'}"
set logscale xy
set xlabel "joints N (7 N states)"
set ylabel "seconds"
set key right bottom
set grid
set xrange [0.8:20]
set xtics ({", ".join(str(r['joints']) for r in rows)})
n2(x) = {first['iprc_s']} * (x / {first['joints']})**2
plot "{data}" using 1:3 with linespoints lw 2 title "analytical iPRC end to end", \\
     "{data}" using 1:4 with linespoints title "  of which the cycle", \\
     "{data}" using 1:2 with linespoints title "one period (events only)", \\
     "{data}" using 1:5 with linespoints title "brute force, 20 phases", \\
     n2(x) with lines dashtype 2 lc rgb "gray" title "N^2 from N = {first['joints']}"
"""
    subprocess.run(["gnuplot"], input=script, text=True, check=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--joints", default="1,2,4,8,16", help="chain sizes (default 1,2,4,8,16)")
    parser.add_argument("--bruteforce-up-to", type=int, default=4,
                        help="largest N whose brute force is run (default 4: it grows fastest)")
    parser.add_argument("--runs", type=int, default=3, help="runs behind each median (default 3)")
    parser.add_argument("--nsprc", default=str(ROOT / "build/apps/nsprc/nsprc"))
    parser.add_argument("--out", default="nsprc-out/chain-scaling")
    parser.add_argument("--plot-only", action="store_true",
                        help="draw DIR/scaling.png again from DIR/scaling.csv")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.plot_only:
        with (out / "scaling.csv").open() as f:
            rows = [{k: (float(v) if v else None) for k, v in r.items()} for r in csv.DictReader(f)]
        for r in rows:
            r["joints"] = int(r["joints"])
        plot(rows, out)
        return 0
    rows = []
    for joints in (int(j) for j in args.joints.split(",")):
        runs = args.runs if joints <= 8 else 1
        b = bench(args.nsprc, joints, runs, joints <= args.bruteforce_up_to, out)
        rows.append({
            "joints": joints,
            "states": 7 * joints,
            "period_s": b["one_period"]["events_only_seconds"],
            "iprc_s": b["adjoint"]["seconds"],
            "cycle_s": b["adjoint"]["cycle_seconds"],
            "iprc_periods": b["adjoint"]["periods"],
            "bruteforce_s": b.get("bruteforce", {}).get("seconds"),
        })
    with (out / "scaling.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    plot(rows, out)
    print("\n| joints | states | one period | iPRC end to end | of which the cycle | "
          "in periods | brute force, 20 phases |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        bf = f"{r['bruteforce_s']:.3g} s" if r["bruteforce_s"] else "not run"
        print(f"| {r['joints']} | {r['states']} | {r['period_s'] * 1e3:.3g} ms | "
              f"{r['iprc_s']:.3g} s | {r['cycle_s']:.3g} s | {r['iprc_periods']:.3g} | {bf} |")
    fit = [r for r in rows if r["joints"] >= 2]
    for key, name in (("period_s", "one period"), ("iprc_s", "iPRC end to end")):
        print(f"growth of {name} over N >= 2: N^{exponent([(r['joints'], r[key]) for r in fit]):.2f}")
    print(f"written: {out / 'scaling.csv'}, {out / 'scaling.png'}")


if __name__ == "__main__":
    sys.exit(main())
