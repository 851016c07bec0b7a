#!/usr/bin/env python3
"""Per-element fits of the example over smoothness weights and noise levels.

For each noise level and seed: a synthetic capture of truth.json (5 probes, 40 markers), then
`sinew fit guess.json ... --parameters per-element --smoothness BETA` for each β. Prints, per
fit: χ² = ‖r‖² of the data against its expectation m − p_eff, the regularization cost, the RMS
error of log E over the tets, the geometric-mean E of the ball's and the matrix's tets against
their true values, iterations, equilibrium solves and wall time.

    examples/08_tissue_fit/per_element_sweep.py --noise 0.01 --beta 0.1 0.3 1 3 10
"""
import argparse
import csv
import json
import math
import subprocess
from pathlib import Path

HERE = Path(__file__).resolve().parent
TRUE_E = {"0": 2e4, "1": 1e5}  # material entry of guess.json -> true modulus (truth.json)


def run(command):
    subprocess.run([str(c) for c in command], check=True, stdout=subprocess.DEVNULL)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sinew", default="build/bin/sinew")
    parser.add_argument("--out", default="results/08_tissue_fit/per_element_sweep")
    parser.add_argument("--noise", type=float, nargs="+", default=[0.01])
    parser.add_argument("--beta", type=float, nargs="+", default=[1.0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1])
    parser.add_argument("--validation", action="store_true", help="also run the leave-one-out fits")
    a = parser.parse_args()
    out = Path(a.out)
    print("noise seed beta  chi2   m-p_eff p_eff  reg_cost rms_logE  E_ball/true E_matrix/true iters sims  wall_s")
    for noise in a.noise:
        for seed in a.seeds:
            capture = out / f"capture_{noise:g}_{seed}"
            run([a.sinew, "capture-synth", HERE / "truth.json", "-o", capture, "--noise", noise,
                 "--measurements", 5, "--markers", 40, "--seed", seed])
            for beta in a.beta:
                fit = out / f"fit_{noise:g}_{seed}_{beta:g}"
                command = [a.sinew, "fit", HERE / "guess.json", capture / "measurements.json", "-o", fit,
                           "--parameters", "per-element", "--smoothness", beta]
                if not a.validation:
                    command.append("--no-validation")
                run(command)
                summary = json.loads((fit / "summary.json").read_text())
                rows = list(csv.DictReader(open(fit / "parameters.csv")))
                errors = [math.log(float(r["youngs_modulus"]) / TRUE_E[r["materials"]]) for r in rows]
                rms = math.sqrt(sum(e * e for e in errors) / len(errors))
                ratio = {}
                for material in TRUE_E:
                    logs = [math.log(float(r["youngs_modulus"])) for r in rows if r["materials"] == material]
                    ratio[material] = math.exp(sum(logs) / len(logs)) / TRUE_E[material]
                m = 3 * summary["markers"] + 5  # marker coordinates and one force per probe
                chi2 = 2 * summary["data_cost"]
                print(f"{noise:<5g} {seed:<4d} {beta:<5g} {chi2:<6.1f} {m - summary['effective_parameters']:<7.1f} "
                      f"{summary['effective_parameters']:<5.1f} {summary['regularization_cost']:<8.2f} {rms:<8.3f} "
                      f"{ratio['1']:<11.3f} {ratio['0']:<13.3f} {summary['iterations']:<5d} {summary['simulations']:<5d} "
                      f"{summary['wall_seconds']:.1f}" + (f"  loo_rms={summary['leave_one_out_rms_marker_error']:.3g}"
                                                          if a.validation else ""))


if __name__ == "__main__":
    main()
