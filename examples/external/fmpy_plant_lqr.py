#!/usr/bin/env python3
"""Plant + LQR closed loop with FMPy, as a tool outside flm-fmu would run our FMUs.

Not run by the build or the tests: FMPy is not packaged for Debian 12 (pip install fmpy in a venv).
It does by hand what `flm-cosim paper` does for run LQR_L050_nodist: a 1 rad step, h = 0.1 ms,
Gauss-Seidel (the controller sees the plant's outputs at t_k before V_m(t_k) goes to the plant: no
delay), 0 to 5 s, samples every 2 ms. Compare its output with results/LQR_L050_nodist.csv.

    python3 fmpy_plant_lqr.py build/fmus [L] > lqr.csv
"""
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def load(fmu_file, name, parameters):
    md = read_model_description(fmu_file)
    folder = extract(fmu_file)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0, stopTime=5.0)
    for k, v in parameters.items():  # parameters before initialisation (FMI 2.0 CS)
        fmu.setReal([vr[k]], [v])
    fmu.enterInitializationMode()
    return fmu, vr, folder


def main():
    fmus = sys.argv[1] if len(sys.argv) > 1 else "build/fmus"
    L = float(sys.argv[2]) if len(sys.argv) > 2 else 0.5
    plant, pv, pdir = load(f"{fmus}/flm_plant.fmu", "plant", {"L": L})
    lqr, cv, cdir = load(f"{fmus}/flm_lqr.fmu", "controller", {})  # keeps L_design = 0.50 m
    y_names = ["theta", "alpha", "theta_dot", "alpha_dot"]

    def transfer(r):
        y = plant.getReal([pv[n] for n in y_names])
        lqr.setReal([cv["r"]] + [cv[n] for n in y_names], [r] + y)
        u = lqr.getReal([cv["V_m"]])[0]
        plant.setReal([pv["V_m"]], [u])
        return y, u

    r, h, n, every = 1.0, 1e-4, 50000, 20  # integer step counter: t_k = k / 10000
    transfer(r)  # initial values, in Initialization Mode
    plant.exitInitializationMode()
    lqr.exitInitializationMode()
    print("time,r,theta,alpha,theta_dot,alpha_dot,V_m")
    y, u = transfer(r)
    print(",".join(repr(x) for x in [0.0, r] + y + [u]))
    for k in range(n):
        t = k / 10000.0
        plant.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        lqr.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        y, u = transfer(r)
        if (k + 1) % every == 0:
            print(",".join(repr(x) for x in [(k + 1) / 10000.0, r] + y + [u]))
    print("K =", [lqr.getReal([cv[f"K_{i}"]])[0] for i in range(1, 5)], file=sys.stderr)
    for fmu, folder in ((plant, pdir), (lqr, cdir)):
        fmu.terminate()
        fmu.freeInstance()
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
