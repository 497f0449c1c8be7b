"""Fitzpatrick et al.'s Fig. 2 from Python: the SNS hip iPRC by the adjoint method (lines) and
by brute force (dots: each state perturbed by 1e-3 of its mean, both ways), saved as a png.

    PYTHONPATH=build/python python3 examples/python/fig2.py [OUT.png]

The command line's `nsprc compare sns-hip --central --eps 1e-3` uses 250 phases (about 20 s on
two cores); 100 are plenty for the figure and take under 10 s. NSPRC_EXAMPLE_PHASES sets
another number (the tests run it with a few).
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")  # a file, no window

import nsprc  # noqa: E402  (after the backend is chosen)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "sns-hip-fig2.png"
    phases = int(os.environ.get("NSPRC_EXAMPLE_PHASES", "100"))
    run = nsprc.compare("sns-hip", phases=phases, central=True, eps=1e-3, progress=True)
    print(run.report(), end="")
    if not run.ok:
        return 1
    # The lines from the adjoint at 1000 phases (30 ms): smooth whatever the dots' number.
    fig = nsprc.plot.compare(run, lines=nsprc.iprc("sns-hip", phases=1000))
    fig.savefig(out, dpi=120)
    print("figure: " + out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
