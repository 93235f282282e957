#!/usr/bin/env python3
"""Side-by-side timing of SymPy's dsolve and harmonic on the module's two examples.

Run from the repository root:

    python3 benches/compare_sympy.py            # SymPy timings, then `cargo bench`, then the table
    python3 benches/compare_sympy.py --no-cargo # reuse target/criterion from an earlier run

It installs nothing. If SymPy is missing it says how to install it (`pip install sympy`) and
stops. The SymPy figure is the median wall time of `dsolve` with the initial conditions over
repeated runs (SymPy's cache is cleared before each run, so every run derives from scratch);
the harmonic figures are criterion's medians of `derive/spring_mass` and
`derive/spring_pendulum` (derivation file text to a complete, self-checked Derivation).
"""

import json
import os
import statistics
import subprocess
import sys
import time

REPEATS = 15


def sympy_examples():
    try:
        import sympy as sp
    except ImportError:
        print("SymPy is not installed. Install it with:\n\n    pip install sympy\n")
        sys.exit(1)
    from sympy.core.cache import clear_cache

    t = sp.symbols("t")
    x = sp.Function("x")

    def spring_mass():
        # Example 1: 10 x'' + 1000 x = 100 cos(8.16 t), x(0) = 0.01, x'(0) = 0.01.
        eq = sp.Eq(10 * x(t).diff(t, 2) + 1000 * x(t), 100 * sp.cos(sp.Rational(204, 25) * t))
        ics = {x(0): sp.Rational(1, 100), x(t).diff(t).subs(t, 0): sp.Rational(1, 100)}
        return sp.dsolve(eq, x(t), ics=ics)

    def spring_pendulum():
        # Example 2, linearised: m l^2 theta'' + (m g l + k a^2) theta = M0 cos(4 pi t).
        m, l, k, g, m0 = 2, sp.Rational(1, 2), 20, sp.Rational(981, 100), 10
        a = l / 2
        eq = sp.Eq(
            m * l**2 * x(t).diff(t, 2) + (m * g * l + k * a**2) * x(t),
            m0 * sp.cos(4 * sp.pi * t),
        )
        ics = {x(0): sp.Rational(7, 40), x(t).diff(t).subs(t, 0): 0}
        return sp.dsolve(eq, x(t), ics=ics)

    results = {}
    for name, fn in [("spring_mass", spring_mass), ("spring_pendulum", spring_pendulum)]:
        samples = []
        for _ in range(REPEATS):
            clear_cache()
            start = time.perf_counter()
            fn()
            samples.append(time.perf_counter() - start)
        results[name] = statistics.median(samples)
    return sp.__version__, results


def criterion_median(bench_id):
    """The median point estimate of a criterion benchmark, in seconds."""
    path = os.path.join("target", "criterion", *bench_id.split("/"), "new", "estimates.json")
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        path = os.path.join(target, "criterion", *bench_id.split("/"), "new", "estimates.json")
    with open(path) as f:
        return json.load(f)["median"]["point_estimate"] * 1e-9


def main():
    version, sympy = sympy_examples()
    if "--no-cargo" not in sys.argv:
        subprocess.run(["cargo", "bench", "--bench", "derive", "--", "derive/"], check=True)
    print()
    print(f"SymPy {version} dsolve with initial conditions vs harmonic derive (medians)")
    print()
    print("| example | SymPy dsolve | harmonic derive | ratio |")
    print("|---|---|---|---|")
    for name in ["spring_mass", "spring_pendulum"]:
        ours = criterion_median(f"derive/{name}")
        theirs = sympy[name]
        print(f"| {name} | {theirs * 1e3:.1f} ms | {ours * 1e6:.0f} µs | {theirs / ours:.0f}× |")


if __name__ == "__main__":
    main()
