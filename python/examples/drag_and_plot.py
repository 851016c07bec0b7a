"""Drag a vertex of a simulated body with a spring handle, and plot its energies over time.

What it shows: the Python API driving a simulation step by step. The cantilever of
examples/01_cantilever hangs under gravity; a spring handle grabs the vertex at its free
top corner, swings it up by 60 degrees about the clamp and back down during the first half of
the run, then lets go. Each step's stats come back as a dict; the energies (kinetic, elastic,
spring and the total with gravity measured from the start) are plotted against time with
matplotlib.

How to run it (after ./build.sh, with Debian's python3):

    /usr/bin/python3 python/examples/drag_and_plot.py
    /usr/bin/python3 python/examples/drag_and_plot.py --steps 60 --output drag.png

What to expect: a line per step in the terminal every 20 steps, then
results/drag_and_plot.png: the spring energy grows while the handle pulls, the elastic
energy follows it, and after the release the beam swings with the kinetic and elastic
energies trading places while the total decays slowly (Backward Euler damps).
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sinew  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[2]


def parse_arguments():
    """The command line: scene, number of steps, output PNG."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default=REPO / "examples" / "01_cantilever" / "scene.json",
                        type=pathlib.Path, help="scene file (default: the cantilever)")
    parser.add_argument("--steps", default=120, type=int, help="steps to simulate (default 120)")
    parser.add_argument("--stiffness", default=2e4, type=float, help="handle stiffness, N/m")
    parser.add_argument("--output", default=pathlib.Path("results") / "drag_and_plot.png",
                        type=pathlib.Path, help="the PNG to write")
    return parser.parse_args()


def drag_target(start, pivot, fraction):
    """The handle's target: `start` turned about the axis z through `pivot` by up to 60 degrees
    and back, as `fraction` goes from 0 to 1."""
    angle = np.radians(60.0) * np.sin(np.pi * fraction)
    c, s = np.cos(angle), np.sin(angle)
    offset = start - pivot
    turned = [c * offset[0] - s * offset[1], s * offset[0] + c * offset[1], offset[2]]
    return pivot + np.array(turned)


def main():
    """Runs the scene with a dragged vertex and writes the energy plot."""
    args = parse_arguments()
    sim = sinew.Simulation(args.scene)
    X = sim.model.rest_positions
    vertex = int(np.argmax(X[:, 0] + X[:, 1]))  # the free end's top corner
    pivot = np.array([X[:, 0].min(), X[vertex, 1], X[vertex, 2]])
    drag_steps = args.steps // 2

    handle = sim.model.handles.attach(vertex, X[vertex], args.stiffness)
    gravity_at_start = sim.energies().get("gravity", 0.0)
    rows = []
    for step in range(args.steps):
        if step < drag_steps:
            sim.model.handles.move(handle, drag_target(X[vertex], pivot, (step + 1) / drag_steps))
        elif step == drag_steps:
            sim.model.handles.release(handle)
        report = sim.step()
        rows.append(report)
        if (step + 1) % 20 == 0 or report["status"] != "ok":
            print(f"step {report['step']:4d}  t = {report['time']:.2f} s  {report['status']:>13}  "
                  f"{report['iterations']} iterations  tip y = {sim.q[vertex, 1]:+.3f} m")

    t = np.array([r["time"] for r in rows])
    kinetic = np.array([r["kinetic_energy"] for r in rows])
    elastic = np.array([r["elastic_energy"] for r in rows])
    springs = np.array([r["springs_energy"] for r in rows])
    gravity = np.array([r.get("gravity_energy", 0.0) for r in rows]) - gravity_at_start
    total = kinetic + elastic + springs + gravity

    figure, axes = plt.subplots(figsize=(8, 4.5), dpi=100)
    for values, label in [(kinetic, "kinetic"), (elastic, "elastic"), (springs, "spring handle"),
                          (gravity, "gravity (from start)"), (total, "total")]:
        axes.plot(t, values, label=label, linewidth=2 if label == "total" else 1.2)
    axes.axvline(drag_steps * sim.dt, color="gray", linestyle=":", label="release")
    axes.set_xlabel("time (s)")
    axes.set_ylabel("energy (J)")
    axes.set_title(f"{sim.scene.name}: vertex {vertex} dragged by a spring handle")
    axes.legend(loc="best", fontsize="small")
    axes.grid(alpha=0.3)
    figure.tight_layout()
    args.output.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.output)
    print(f"{len(rows)} steps; energy plot written to {args.output}")


if __name__ == "__main__":
    main()
