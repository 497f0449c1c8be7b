"""Tuning the SNS hip's sensory feedback: for a few feedback conductances gfb, the period's
sensitivity to three parameters and the phase where the iPRC of the hip angle peaks (where a
push on the hip shifts the rhythm most).

    PYTHONPATH=build/python python3 examples/python/tune_feedback.py
"""

import numpy as np

import nsprc

PARAMETERS = ["gfb", "dEfb", "gsyn"]  # the feedback's strength and reversal, the CPG's coupling


def main():
    model = nsprc.load("sns-hip")
    theta = [s["name"] for s in model.states].index("theta")
    for gfb in np.linspace(0.05, 0.3, 6):
        model["gfb"] = gfb
        run = nsprc.sensitivity(model, PARAMETERS, phases=250)
        if not run.ok:  # a numerical failure is a record: say why and go on
            print("gfb %.3g uS: %s: %s" % (gfb, run.status, run.message.splitlines()[0]))
            continue
        slopes = ", ".join("dT/d%s %.4g %s" % (row["parameter"], row["dT_dp"], row["dT_dp_unit"])
                           for row in run.table)
        z = run.iprc.z[:, theta] / (180 / np.pi)  # per degree, as the plots show it
        peak = int(np.argmax(np.abs(z)))
        print("gfb %.3g uS: period %.6g ms, %s; |z_theta| peaks at phase %.3f (%+.3g ms/deg)"
              % (gfb, run.period, slopes, run.iprc.t[peak] / run.period, z[peak]))


if __name__ == "__main__":
    main()
