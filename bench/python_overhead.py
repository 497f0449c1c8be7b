"""What `import nsprc` costs over the library: nsprc.iprc("sns-hip") timed from Python, against
the same calls' time inside the library (the record's seconds, which the api measures around the
whole run: model copy, validation, cycle, adjoint), and optionally against `nsprc bench`'s own
figure of the analytical iPRC end to end (cycle from the initial state + adjoint, median of 5).

    PYTHONPATH=build/python python3 bench/python_overhead.py [--runs N] [--bench]

The overhead of each call is its wall time from Python less its time inside the library, so the
machine's drift between calls cancels; the medians are printed. --bench adds the library's own
figure, measured in the same process (its brute force at 250 phases takes about 20 s more).
"""

import argparse
import statistics
import time

import nsprc


def timed(call, runs):
    """[(wall seconds, seconds inside the library)] of `runs` calls, after one to warm up."""
    call()
    out = []
    for _ in range(runs):
        start = time.perf_counter()
        record = call()
        out.append((time.perf_counter() - start, record.seconds))
        assert record.ok, record.message
    return out


def summary(label, samples):
    wall = statistics.median(w for w, _ in samples)
    inside = statistics.median(s for _, s in samples)
    overhead = statistics.median(w - s for w, s in samples)
    print("%-38s %8.2f ms %8.2f ms %8.3f ms  %5.2f %%"
          % (label, 1e3 * wall, 1e3 * inside, 1e3 * overhead, 100 * overhead / inside))
    return wall


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=30)
    parser.add_argument("--bench", action="store_true", help="also nsprc bench's figure")
    args = parser.parse_args()
    model = nsprc.load("sns-hip")
    print("sns-hip, analytical iPRC at 250 phases, median of %d calls:" % args.runs)
    print("%-38s %11s %11s %11s  %7s" % ("", "from Python", "in library", "overhead", "of it"))
    wall = summary("nsprc.iprc(model)", timed(lambda: nsprc.iprc(model), args.runs))
    summary("nsprc.iprc('sns-hip') (load included)", timed(lambda: nsprc.iprc("sns-hip"),
                                                          args.runs))
    if args.bench:
        figure = nsprc.bench("sns-hip").timings["adjoint_seconds"]
        print("nsprc bench's analytical iPRC end to end: %.2f ms; nsprc.iprc(model) from "
              "Python %.2f ms: %+.1f %%" % (1e3 * figure, 1e3 * wall, 100 * (wall / figure - 1)))


if __name__ == "__main__":
    main()
