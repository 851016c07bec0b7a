"""Plots of a Sinew run's per-step stats (stats.csv), written by `sinew plot RUN_DIR -o DIR`.

Usage: python3 plot_stats.py RUN_DIR OUTPUT_DIR
Writes energy.png, iterations.png, residual.png, step_time.png and overview.png (all four),
each atomically (a temporary file, then a rename). Exit status 1 with a message naming the file
on bad input, 2 when matplotlib is missing.
"""
import csv
import math
import os
import sys


def fail(message, status=1):
    sys.stderr.write("error: " + message + "\n")
    sys.exit(status)


def read_stats(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        fail(f"{path}: cannot read the file ({e.strerror}); is this a run folder written by `sinew run`?")
    if not rows:
        fail(f"{path}: the file is empty")
    header, body = rows[0], rows[1:]
    if "step" not in header:
        fail(f"{path}:1: no 'step' column: not a Sinew stats table")
    columns = {name: [] for name in header}
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            fail(f"{path}:{number}: {len(row)} values for {len(header)} columns")
        for name, text in zip(header, row):
            try:
                columns[name].append(float(text))
            except ValueError:
                columns[name].append(text)
    if not body:
        fail(f"{path}: no steps recorded")
    return columns


def numeric(columns, name):
    values = columns.get(name)
    if values is None or not all(isinstance(v, float) for v in values):
        return None
    return values


def save(figure, directory, name):
    final = os.path.join(directory, name)
    partial = os.path.join(directory, f".{name}.partial-{os.getpid()}.png")
    # No software/date metadata: the same stats give the same bytes.
    figure.savefig(partial, dpi=110, metadata={"Software": None})
    os.replace(partial, final)


def main():
    if len(sys.argv) != 3:
        fail("usage: plot_stats.py RUN_DIR OUTPUT_DIR", 2)
    run, out = sys.argv[1], sys.argv[2]
    columns = read_stats(os.path.join(run, "stats.csv"))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail("matplotlib is not installed (Debian: python3-matplotlib)", 2)
    os.makedirs(out, exist_ok=True)
    step = numeric(columns, "step")
    time = numeric(columns, "time") or step

    def energy(ax):
        names = ["kinetic_energy"] + [n for n in columns if n.endswith("_energy") and n != "kinetic_energy"]
        total = [0.0] * len(time)
        for name in names:
            values = numeric(columns, name)
            if values is None:
                continue
            total = [a + b for a, b in zip(total, values)]
            ax.plot(time, values, label=name.replace("_energy", "").replace("_", " "))
        ax.plot(time, total, "k--", linewidth=1, label="total")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("energy (J)")
        ax.set_title("Energy terms")
        ax.legend(fontsize="small")

    def iterations(ax):
        for name, style in (("iterations", "-"), ("backtracks", ":")):
            values = numeric(columns, name)
            if values is not None:
                ax.step(step, values, style, where="mid", label=name)
        ax.set_xlabel("step")
        ax.set_ylabel("count per step")
        ax.set_title("Newton iterations and line-search backtracks")
        ax.legend(fontsize="small")

    def residual(ax):
        plotted = False
        for name, label in (("initial_residual", "at the step's start"), ("residual", "at convergence")):
            values = numeric(columns, name)
            if values is None:
                continue
            positive = [(s, v) for s, v in zip(step, values) if v > 0 and math.isfinite(v)]
            if positive:
                ax.semilogy([p[0] for p in positive], [p[1] for p in positive], label=label)
                plotted = True
        ax.set_xlabel("step")
        ax.set_ylabel("gradient norm (stopping measure)")
        ax.set_title("Gradient norm")
        if plotted:
            ax.legend(fontsize="small")

    def step_time(ax):
        for name in ("step_seconds", "assembly_seconds", "solve_seconds", "line_search_seconds"):
            values = numeric(columns, name)
            if values is not None:
                ax.plot(step, [1e3 * v for v in values], label=name.replace("_seconds", "").replace("_", " "))
        ax.set_xlabel("step")
        ax.set_ylabel("wall time (ms)")
        ax.set_title("Time per step")
        ax.legend(fontsize="small")

    panels = (("energy.png", energy), ("iterations.png", iterations), ("residual.png", residual),
              ("step_time.png", step_time))
    for name, draw in panels:
        figure, ax = plt.subplots(figsize=(8, 4.5))
        draw(ax)
        ax.grid(True, alpha=0.3)
        figure.tight_layout()
        save(figure, out, name)
        plt.close(figure)
    figure, axes = plt.subplots(2, 2, figsize=(14, 8))
    for ax, (_, draw) in zip(axes.flat, panels):
        draw(ax)
        ax.grid(True, alpha=0.3)
    figure.tight_layout()
    save(figure, out, "overview.png")
    plt.close(figure)
    print(" ".join(os.path.join(out, name) for name in [p[0] for p in panels] + ["overview.png"]))


if __name__ == "__main__":
    main()
