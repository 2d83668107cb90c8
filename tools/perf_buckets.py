#!/usr/bin/env python3
"""Shares of a flat `perf` profile by part of the program.

    perf record -F 999 -o prof.data target/release/upright predict STUDY --out DIR --quiet
    perf report -i prof.data --no-children --sort sym --stdio > prof.txt
    python3 tools/perf_buckets.py prof.txt

Each symbol's self time goes to one part, by the crate or library its name shows: the
sparse linear algebra (feral, faer and its SIMD kernels), the interior-point method
(ripopt), upright's derivative tape, the rest of its transcription, the model and the
formulation (with libm's transcendental functions), the simulation, the IOC upper level,
memory management, the kernel, and the rest.
"""
import collections
import re
import sys

PARTS = [
    ("linear algebra (feral, faer)", r"feral|faer|libpulp|gemm|dyn_stack"),
    ("interior point (ripopt)", r"ripopt"),
    ("derivative tape (upright_ocp::tape)", r"upright_ocp::tape"),
    ("transcription, rest of upright_ocp", r"upright_ocp"),
    ("upper level (upright_ioc)", r"upright_ioc"),
    ("simulation (upright_sim)", r"upright_sim"),
    ("model and formulation (upright_model, upright_problem, libm)",
     r"upright_model|upright_problem|upright_scalar|num_dual|__(sincos|atan|ieee754|exp|tanh|sin|cos|log|pow|asin)|^exp@"),
    ("memory (allocation, copies)",
     r"mem(move|cpy|set)|malloc|free|realloc|calloc|_int_|alloc::|unlink_chunk|__rust_alloc|from_elem|from_iter"),
]


def main(path):
    shares = collections.OrderedDict((name, 0.0) for name, _ in PARTS)
    shares["kernel"] = 0.0
    shares["rest"] = 0.0
    for line in open(path, encoding="utf-8", errors="replace"):
        m = re.match(r"\s*([\d.]+)%\s+\[(.)\]\s+(.*)", line)
        if not m:
            continue
        share, kind, symbol = float(m.group(1)), m.group(2), m.group(3)
        if kind == "k":
            shares["kernel"] += share
            continue
        for name, pattern in PARTS:
            if re.search(pattern, symbol):
                shares[name] += share
                break
        else:
            shares["rest"] += share
    for name, share in shares.items():
        print(f"{name:<62} {share:5.1f} %")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: perf_buckets.py PERF_REPORT.txt")
    main(sys.argv[1])
