#!/usr/bin/env python3
"""Prints Sinew's benchmark tables and ratios from Google Benchmark JSON; writes a summary.

Usage: report.py RESULTS.json [--summary SUMMARY.json]

RESULTS.json is what `sinew_bench --benchmark_out=FILE --benchmark_out_format=json` writes,
preferably with --benchmark_repetitions=N --benchmark_report_aggregates_only=true: each
benchmark's median aggregate is used (the median of its runs when it has no aggregate), and its
"min" aggregate for the "least contended" column. Standard library only (Debian's python3).
"""

import argparse
import json
import math
import re
import statistics
import sys

UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
# What Google Benchmark appends to a benchmark's name.
SUFFIX = re.compile(r"/(real_time|manual_time|iterations:\d+|repeats:\d+|min_time:[\d.]+)$")
META_KEYS = {
    "name", "family_index", "per_family_instance_index", "run_name", "run_type",
    "repetitions", "repetition_index", "threads", "iterations", "real_time", "cpu_time",
    "time_unit", "aggregate_name", "aggregate_unit", "error_occurred", "error_message", "label",
}
BOXES = ["box_1k", "box_10k", "box_100k", "box_1M"]
REAL = ["bunny", "armadillo", "hand"]
VARIANTS = ("factor_every", "reuse", "pcg")

# The targets: (ratio, comparison, bound, what).
TARGETS = [
    ("R_floor/box_100k", "<=", 1.3, "Newton iteration / (factorize + solve), ~100k tets"),
    ("R_floor/box_10k", "<=", 1.6, "Newton iteration / (factorize + solve), ~10k tets"),
    ("R_naive/box_10k", ">=", 5.0, "naive Newton iteration / Sinew's, ~10k tets"),
    ("assembly_Mtets_per_s/box_100k", ">=", 1.0,
     "ψ + ∇ψ + projected H into the matrix, all threads, ~100k tets (M tets/s)"),
    ("R_reuse/box_100k", "<=", 0.5, "s/step, factorization reuse / factor every iteration"),
]


def base_name(name):
    while True:
        stripped = SUFFIX.sub("", name)
        if stripped == name:
            return name
        name = stripped


def seconds_of(b):
    return b["real_time"] * UNIT_SECONDS[b["time_unit"]]


def entry_of(benchmarks):
    """Seconds and counters: the median over the given entries (one for an aggregate)."""
    counters = {}
    for k, v in benchmarks[0].items():
        if k not in META_KEYS and isinstance(v, (int, float)):
            counters[k] = statistics.median(b[k] for b in benchmarks if k in b)
    return {"seconds": statistics.median(seconds_of(b) for b in benchmarks),
            "counters": counters, "repetitions": benchmarks[0].get("repetitions", len(benchmarks))}


def load(path):
    """The JSON context and, per benchmark (base name, in run order), its median entry with its
    fastest repetition under "min"; {"error": True} for benchmarks that failed."""
    with open(path) as f:
        data = json.load(f)
    aggregates, runs, failed = {}, {}, set()
    for b in data.get("benchmarks", []):
        key = base_name(b.get("run_name", b["name"]))
        runs.setdefault(key, [])
        if b.get("error_occurred"):
            failed.add(key)
        elif b.get("run_type") == "aggregate":
            aggregates[(key, b.get("aggregate_name"))] = b
        else:
            runs[key].append(b)
    results = {}
    for key, entries in runs.items():
        if (key, "median") in aggregates:
            results[key] = entry_of([aggregates[(key, "median")]])
            if (key, "min") in aggregates:
                results[key]["min"] = entry_of([aggregates[(key, "min")]])
        elif entries:
            results[key] = entry_of(entries)
            results[key]["min"] = {
                "seconds": min(seconds_of(b) for b in entries),
                "counters": {k: min(b[k] for b in entries if k in b)
                             for k in results[key]["counters"]}}
        if key in failed or key not in results:
            results[key] = {"error": True}
    return data.get("context", {}), results


class Results:
    """Look-ups that give None for what was not run or failed."""

    def __init__(self, results):
        self.r = results
        counts = {int(m.group(1)) for m in (re.search(r"/threads=(\d+)$", n) for n in results) if m}
        self.tmax = max(counts, default=1)
        present = {n.split("/")[2] for n in results if n.count("/") >= 2}
        self.meshes = [m for m in BOXES + REAL if m in present]

    def get(self, name, stat="median"):
        e = self.r.get(name)
        if e is None or e.get("error"):
            return None
        return e if stat == "median" else e.get(stat)

    def seconds(self, name, stat="median"):
        e = self.get(name, stat)
        return e["seconds"] if e else None

    def counter(self, name, counter, stat="median"):
        e = self.get(name, stat)
        return e["counters"].get(counter) if e else None


def fmt_time(s):
    if s is None:
        return "–"
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    return f"{s * 1e6:.3g} µs"


def fmt_num(x, digits=3):
    if x is None:
        return "–"
    if isinstance(x, float) and (math.isnan(x) or math.isinf(x)):
        return str(x)
    return f"{x:.{digits}g}"


def ratio(a, b):
    return a / b if a is not None and b else None


def table(title, header, rows):
    widths = [max(len(str(c)) for c in column) for column in zip(header, *rows)]
    lines = [f"\n## {title}\n",
             "| " + " | ".join(str(h).ljust(w) for h, w in zip(header, widths)) + " |",
             "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    for row in rows:
        lines.append("| " + " | ".join(str(c).ljust(w) for c, w in zip(row, widths)) + " |")
    return "\n".join(lines)


class Report:
    def __init__(self, context, results):
        self.context = context
        self.R = Results(results)
        self.tmax = self.R.tmax
        self.out = []
        self.summary = {"ratios": {}, "least_contended": {}, "exponents": {},
                        "thread_speedup": {}, "targets": []}

    def ratio_found(self, key, value, fastest=None):
        if value is not None:
            self.summary["ratios"][key] = value
        if fastest is not None:
            self.summary["least_contended"][key] = fastest

    def speedup(self, key, one, many):
        s = ratio(one, many)
        if s is not None and self.tmax > 1:
            self.summary["thread_speedup"][key] = s

    def tets(self, mesh):
        return self.R.counter(f"assembly/energy/{mesh}/threads={self.tmax}", "tets")

    def header(self):
        c = self.context
        loads = sorted(e["counters"]["load_avg_1m"] for e in self.R.r.values()
                       if not e.get("error") and "load_avg_1m" in e["counters"])
        start = ", ".join(f"{x:.2f}" for x in c.get("load_avg", []))
        self.out += ["# Sinew benchmarks (medians)", "",
                     f"BLAS: {c.get('blas', 'unknown')}",
                     f"Threads: {c.get('sinew_threads', '?')}; mode: {c.get('mode', '?')}; "
                     f"real meshes: {c.get('real_meshes', '?')}",
                     f"Host: {c.get('num_cpus', '?')} CPUs at {c.get('mhz_per_cpu', '?')} MHz, "
                     f"{c.get('date', '')}; load average at start: {start or '?'}"]
        if loads:
            self.out.append(
                f"Load average (1 min) at the end of each benchmark: min {loads[0]:.2f}, median "
                f"{statistics.median(loads):.2f}, max {loads[-1]:.2f} (above "
                f"{c.get('sinew_threads', '?')}: other work shared the CPUs)")

    def materials(self):
        R = self.R
        names = list(dict.fromkeys(n.split("/")[2] for n in R.r if n.startswith("materials/")))
        kinds = [("psi", "ψ"), ("psi_P", "ψ+P"), ("psi_P_H_clamp", "ψ+P+H (PSD clamp)"),
                 ("psi_P_H_exact", "ψ+P+H (exact)")]
        rows = []
        for m in names:
            rate = [R.counter(f"materials/{k}/{m}", "items_per_second") for k, _ in kinds]
            analytic = R.counter(f"materials/psi_P_H_clamp/{m}", "analytic_projection")
            rows.append([m] + [fmt_num(r / 1e6 if r else None) for r in rate]
                        + ["analytic" if analytic else "numeric 9×9"])
        if rows:
            self.out.append(table("Material kernels, one thread (M tets/s)",
                                  ["material"] + [k[1] for k in kinds] + ["projection"], rows))

    def assembly(self):
        R, t = self.R, self.tmax
        rows = []
        for mesh in R.meshes:
            def rate(what, threads):
                v = R.counter(f"assembly/{what}/{mesh}/threads={threads}", "items_per_second")
                return v / 1e6 if v is not None else None
            tets = self.tets(mesh)
            rows.append([mesh, fmt_num(tets, 7), fmt_num(rate("energy", t)),
                         fmt_num(rate("gradient", t)), fmt_num(rate("grad_hess_clamp", t)),
                         fmt_num(rate("psi_grad_hess_clamp", 1)),
                         fmt_num(rate("psi_grad_hess_clamp", t)),
                         fmt_num(rate("objective", 1)), fmt_num(rate("objective", t)),
                         fmt_time(R.seconds(f"assembly/objective/{mesh}/threads={t}"))])
            fastest = R.seconds(f"assembly/psi_grad_hess_clamp/{mesh}/threads={t}", "min")
            self.ratio_found(f"assembly_Mtets_per_s/{mesh}", rate("psi_grad_hess_clamp", t),
                             tets / fastest / 1e6 if tets and fastest else None)
            for what in ("psi_grad_hess_clamp", "objective"):
                name = f"assembly/{what}/{mesh}/threads=%d"
                self.speedup(f"assembly_{what}/{mesh}", R.seconds(name % 1), R.seconds(name % t))
        if rows:
            self.out.append(table(
                f"Global assembly (M tets/s; {t} threads unless marked 1t)",
                ["mesh", "tets", "ψ", "∇ψ", "∇ψ+H clamp", "ψ+∇ψ+H clamp 1t",
                 f"ψ+∇ψ+H clamp {t}t", "Newton objective 1t", f"Newton objective {t}t",
                 "objective time"], rows))

    def linear_solvers(self):
        R, t = self.R, self.tmax
        rows = []
        for mesh in R.meshes:
            def name(what, threads=t):
                return f"linear_solvers/{what}/{mesh}/threads={threads}"
            factorize = R.seconds(name("cholmod_factorize"))
            flops = R.counter(name("cholmod_factorize"), "factor_flops")
            metis_flops = R.counter(name("cholmod_metis_factorize_solve"), "factor_flops")
            rows.append([mesh, fmt_num(R.counter(name("pcg"), "dofs"), 7),
                         fmt_num(R.counter(name("pcg"), "nonzeros"), 4),
                         fmt_num(R.counter(name("cholmod_factorize"), "factor_nonzeros"), 4),
                         fmt_time(R.seconds(name("cholmod_analyze"))), fmt_time(factorize),
                         fmt_time(R.seconds(name("cholmod_solve"))),
                         fmt_time(R.seconds(name("cholmod_factorize_solve", 1))),
                         fmt_time(R.seconds(name("cholmod_factorize_solve"))),
                         fmt_num(flops / factorize / 1e9 if flops and factorize else None),
                         fmt_time(R.seconds(name("cholmod_metis_factorize_solve"))),
                         fmt_num(ratio(metis_flops, flops)),
                         fmt_time(R.seconds(name("eigen_ldlt_factorize_solve"))),
                         fmt_time(R.seconds(name("pcg"))),
                         fmt_num(R.counter(name("pcg"), "cg_iterations"))])
            self.speedup(f"cholmod_factorize_solve/{mesh}",
                         R.seconds(name("cholmod_factorize_solve", 1)),
                         R.seconds(name("cholmod_factorize_solve")))
        if rows:
            self.out.append(table(
                "Linear solvers on the first Newton matrix",
                ["mesh", "dofs", "nnz(H) upper", "nnz(L)", "analyze", "factorize", "solve",
                 "fact+solve 1t", f"fact+solve {t}t", "factor GFLOP/s", "METIS f+s",
                 "METIS/default flops", "eigen LDLᵀ f+s", "pcg (η=0.1)", "CG its"], rows))

    def newton(self):
        R, t = self.R, self.tmax
        rows = []
        for mesh in R.meshes:
            it = f"newton/iteration_cholmod/{mesh}/threads=%d"
            naive_name = f"newton/iteration_naive/{mesh}"
            pcg_name = f"newton/iteration_pcg/{mesh}/threads={t}"
            one, many, naive = R.seconds(it % 1), R.seconds(it % t), R.seconds(naive_name)
            floor_separate = R.seconds(f"linear_solvers/cholmod_factorize_solve/{mesh}/threads={t}")
            # Paired: the median of per-pair ratios, then the median over repetitions.
            r_floor, r_naive = R.counter(it % t, "r_floor"), R.counter(naive_name, "r_naive")
            phases = ""
            c = R.get(it % t)
            if c:
                keys = ("assembly_s", "factorize_s", "solve_s", "line_search_s")
                total = sum(c["counters"].get(k, 0) for k in keys) or 1
                phases = " / ".join(f"{100 * c['counters'].get(k, 0) / total:.0f}" for k in keys)
            rows.append([mesh, fmt_time(one), fmt_time(many), phases, fmt_num(r_floor),
                         fmt_num(ratio(many, floor_separate)), fmt_time(R.seconds(pcg_name)),
                         fmt_num(R.counter(pcg_name, "cg_iterations")), fmt_time(naive),
                         fmt_num(r_naive), fmt_num(ratio(naive, many)), fmt_num(ratio(naive, one)),
                         fmt_num(R.counter(naive_name, "direction_rel_diff"), 2)])
            self.ratio_found(f"R_floor/{mesh}", r_floor,
                             ratio(R.seconds(it % t, "min"), R.counter(it % t, "floor_s", "min")))
            self.ratio_found(f"R_floor_separate/{mesh}", ratio(many, floor_separate))
            self.ratio_found(f"R_naive/{mesh}", r_naive,
                             ratio(R.seconds(naive_name, "min"),
                                   R.counter(naive_name, "sinew_s", "min")))
            self.ratio_found(f"R_naive_separate/{mesh}", ratio(naive, many))
            self.ratio_found(f"R_naive_vs_1thread/{mesh}", ratio(naive, one))
            self.speedup(f"newton_iteration_cholmod/{mesh}", one, many)
        if rows:
            self.out.append(table(
                "One Newton iteration (assemble + factorize + solve + line search)",
                ["mesh", "cholmod 1t", f"cholmod {t}t", "% asm/fact/solve/ls", "R_floor",
                 "R_floor sep.", "pcg", "CG its", "naive (serial)", "R_naive", "R_naive sep.",
                 "R_naive vs 1t", "naive dir. diff"], rows))
            self.out.append("\nR_floor, R_naive: paired (the denominator timed beside the "
                            "numerator, in the same loop); sep.: from separate benchmarks of the "
                            "same run; vs 1t: against Sinew on one thread.")

    def steps(self):
        R = self.R
        rows = []
        for mesh in R.meshes:
            def name(what):
                return f"time_integration/{what}/{mesh}"
            rows.append([mesh, fmt_time(R.seconds(name("step_cholmod"))),
                         fmt_num(R.counter(name("step_cholmod"), "newton_per_step")),
                         fmt_time(R.seconds(name("step_pcg"))),
                         fmt_num(R.counter(name("step_pcg"), "newton_per_step")),
                         fmt_num(R.counter(name("step_pcg"), "cg_per_step")),
                         fmt_num(R.counter(name("peak_memory_cholmod"), "bytes_per_tet")),
                         fmt_num(R.counter(name("peak_memory_cholmod"), "peak_rss_mib"), 4),
                         fmt_num(R.counter(name("peak_memory_pcg"), "bytes_per_tet")),
                         fmt_num(R.counter(name("peak_memory_pcg"), "peak_rss_mib"), 4)])
        if rows:
            self.out.append(table(
                "One Backward Euler step (to tolerance 1e-8); peak memory of a one-step process",
                ["mesh", "step cholmod", "Newton its", "step pcg", "Newton its", "CG its",
                 "bytes/tet cholmod", "peak MiB", "bytes/tet pcg", "peak MiB"], rows))

    def growth(self):
        R, t = self.R, self.tmax
        series = [("step cholmod", "time_integration/step_cholmod/{}", None),
                  ("step pcg", "time_integration/step_pcg/{}", None),
                  ("Newton iteration cholmod", f"newton/iteration_cholmod/{{}}/threads={t}", None),
                  ("cholmod factorize", f"linear_solvers/cholmod_factorize/{{}}/threads={t}", None),
                  ("assembly (objective)", f"assembly/objective/{{}}/threads={t}", None),
                  ("peak memory cholmod", "time_integration/peak_memory_cholmod/{}",
                   "bytes_per_tet"),
                  ("peak memory pcg", "time_integration/peak_memory_pcg/{}", "bytes_per_tet")]
        boxes = [m for m in BOXES if m in R.meshes]
        pairs = list(zip(boxes, boxes[1:]))
        rows = []
        for label, pattern, per_tet in series:
            row = [label]
            for a, b in pairs:
                na, nb = self.tets(a), self.tets(b)
                if per_tet:
                    qa = R.counter(pattern.format(a), per_tet)
                    qb = R.counter(pattern.format(b), per_tet)
                    qa, qb = (qa * na if qa and na else None), (qb * nb if qb and nb else None)
                else:
                    qa, qb = R.seconds(pattern.format(a)), R.seconds(pattern.format(b))
                p = (math.log(qb / qa) / math.log(nb / na)
                     if qa and qb and na and nb and qa > 0 and qb > 0 else None)
                row.append(fmt_num(p))
                if p is not None:
                    self.summary["exponents"][f"{label} {a}->{b}"] = p
            rows.append(row)
        if pairs:
            self.out.append(table(
                "Growth with mesh size: exponent p in time ∝ tets^p (memory: total bytes)",
                ["quantity"] + [f"{a} → {b}" for a, b in pairs], rows))

    def dynamic(self):
        R = self.R
        rows = []
        for mesh in R.meshes:
            name = f"time_integration/dynamic/{mesh}"
            if not R.get(name):
                continue

            def c(k, stat="median"):
                return R.counter(name, k, stat)

            def each(quantity, digits=2):
                return " / ".join(fmt_num(c(f"{v}_{quantity}"), digits) for v in VARIANTS)
            rows.append([mesh] + [fmt_time(c(f"{v}_s_per_step")) for v in VARIANTS]
                        + [fmt_num(c("R_reuse")), fmt_num(c("R_pcg")), each("newton_per_step"),
                           each("factorizations_per_step"), each("cg_per_step", 3),
                           " / ".join(fmt_num(c(f"{v}_max_diff_m"), 2) for v in VARIANTS[1:]),
                           fmt_num(c("max_displacement_m"))])
            reference = c("factor_every_s_per_step", "min")
            self.ratio_found(f"R_reuse/{mesh}", c("R_reuse"),
                             ratio(c("reuse_s_per_step", "min"), reference))
            self.ratio_found(f"R_pcg/{mesh}", c("R_pcg"),
                             ratio(c("pcg_s_per_step", "min"), reference))
        if rows:
            steps = self.context.get("dynamic_steps", "?")
            self.out.append(table(
                f"Dynamic cantilever released bent under gravity: s/step ({steps} steps after a "
                "warm-up step)",
                ["mesh", "factor every it.", "reuse", "pcg", "R_reuse", "R_pcg",
                 "Newton/step (fe/reuse/pcg)", "factorizations/step", "CG its/step",
                 "max |Δx| vs fe (reuse/pcg, m)", "max displacement (m)"], rows))

    def scaling(self):
        speedups = self.summary["thread_speedup"]
        if speedups:
            self.out.append(table(f"Thread scaling: speed-up 1 → {self.tmax} threads",
                                  ["benchmark", "speed-up"],
                                  [[k, fmt_num(v)] for k, v in speedups.items()]))

    def targets(self):
        verdict = {None: "not measured", True: "met", False: "MISSED"}

        def check(value, op, bound):
            return None if value is None else (value <= bound if op == "<=" else value >= bound)
        rows = []
        for key, op, bound, what in TARGETS:
            value = self.summary["ratios"].get(key)
            fastest = self.summary["least_contended"].get(key)
            met, met_fastest = check(value, op, bound), check(fastest, op, bound)
            rows.append([key, fmt_num(value), f"{op} {bound}", verdict[met], fmt_num(fastest),
                         verdict[met_fastest], what])
            self.summary["targets"].append({
                "ratio": key, "value": value, "target": f"{op} {bound}", "met": met,
                "least_contended": fastest, "least_contended_met": met_fastest, "what": what})
        for key, value in self.summary["ratios"].items():
            if key.startswith("R_pcg/"):
                rows.append([key, fmt_num(value), "(reported)", "",
                             fmt_num(self.summary["least_contended"].get(key)), "",
                             "s/step, pcg / factor every iteration"])
        self.out.append(table("Ratios against the targets",
                              ["ratio", "median", "target", "", "least contended", "", "what"],
                              rows))
        self.out.append("\nmedian: from the median repetition (paired ratios: the median of the "
                        "per-pair ratios); least contended: from each benchmark's fastest "
                        "repetition.")

    def text(self):
        for section in (self.header, self.materials, self.assembly, self.linear_solvers,
                        self.newton, self.steps, self.growth, self.dynamic, self.scaling,
                        self.targets):
            section()
        return "\n".join(self.out) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", help="Google Benchmark JSON output of sinew_bench")
    parser.add_argument("--summary", help="where to write the JSON summary")
    args = parser.parse_args()
    context, results = load(args.results)
    report = Report(context, results)
    sys.stdout.write(report.text())
    if args.summary:
        summary = dict(report.summary, context=context, benchmarks=results)
        with open(args.summary, "w") as f:
            json.dump(summary, f, indent=2, sort_keys=True)
            f.write("\n")
        print(f"\nsummary: {args.summary}")


if __name__ == "__main__":
    main()
