"""The Python bindings' cost, side by side with the C++ library in one run (bench/run):

  python/trivial_call        a call that does no work (ns per call): the binding overhead
  python/flat_state_1        one flatness sample from Python (a FlatOutput in, a dict out)
  python/flat_state_batch    the full forward map over 10^5 samples in one call, ns/sample,
                             against BM_FlatnessForwardFull (C++, the same lissajous samples,
                             the same flat_state per sample) measured just before: target
                             ratio <= 1.5, and against the same library loop timed inside
                             this process (_time_flat_state_loop: flat_state over the same
                             10^5 samples from a std::vector); the target holds for both. The
                             batch also reads its input from numpy (finiteness checked) and
                             writes 75 numbers per sample into fresh numpy arrays (one block
                             per call, reused once freed); the C++ benchmark keeps one
                             FlatState in cache.
  python/flat_state_out      the same into the caller's arrays (out=, the previous result).
  python/flat_inputs_batch   the lean map (flat_inputs) the same way, against BM_FlatnessForward.

Usage: /usr/bin/python3 bench/python_bindings.py --build DIR [--samples N]
(DIR/python holds the package, DIR/bench/flatflight_bench the C++ benchmarks). Exits 1 when
the batch ratio is over its target.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import time

TARGET = 1.5


def best_of(fn, repeat, number):
    """CPU seconds per call (user + system, as Google Benchmark's default CPU time): the best
    of `repeat` timings of `number` calls. CPU time, not wall time: on a shared machine the
    wall clock counts other processes' turns."""
    best = float("inf")
    for _ in range(repeat):
        start = time.process_time()
        for _ in range(number):
            fn()
        best = min(best, (time.process_time() - start) / number)
    return best


def cxx_ns_per_sample(build, name):
    out = subprocess.run([str(build / "bench" / "flatflight_bench"),
                          f"--benchmark_filter=^{name}$",
                          "--benchmark_min_time=0.5", "--benchmark_repetitions=5",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True)
    runs = [b for b in json.loads(out.stdout)["benchmarks"] if b.get("run_type") == "iteration"]
    return min(b["ns_per_sample"] for b in runs)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=pathlib.Path, required=True)
    parser.add_argument("--samples", type=int, default=100_000)
    args = parser.parse_args()
    sys.path.insert(0, str(args.build / "python"))
    import numpy as np
    import flatflight as ff

    vehicle = ff.vehicle("crazyflie")
    ref = ff.builtin_reference("lissajous")
    n = args.samples
    flats = ref.flat_outputs(ref.period * np.arange(n) / n)
    one = ref.at(0.3)
    identity = np.eye(3)

    trivial = best_of(lambda: ff.rotation_angle(identity), 7, 20_000)
    single = best_of(lambda: ff.flat_state(vehicle, one), 7, 5_000)
    cxx = cxx_ns_per_sample(args.build, "BM_FlatnessForwardFull")
    batch = best_of(lambda: ff.flat_state(vehicle, flats), 7, 3) / n * 1e9
    cxx_here = ff._core._time_flat_state_loop(vehicle, flats, 7)
    previous = ff.flat_state(vehicle, flats)
    into = best_of(lambda: ff.flat_state(vehicle, flats, out=previous), 7, 3) / n * 1e9
    ratio = batch / min(cxx, cxx_here)
    cxx_lean = cxx_ns_per_sample(args.build, "BM_FlatnessForward")
    lean = best_of(lambda: ff.flat_inputs(vehicle, flats), 7, 3) / n * 1e9

    rows = [
        ("python/trivial_call (rotation_angle of a 3x3)", f"{trivial * 1e9:.4g} ns", ""),
        ("python/flat_state_1 (one FlatOutput -> dict)", f"{single * 1e9:.4g} ns",
         f"cxx_ns_per_sample={cxx:.4g}"),
        (f"python/flat_state_batch ({n} samples, one call)", f"{batch * n / 1e6:.4g} ms",
         f"ns_per_sample={batch:.4g}  cxx_ns_per_sample={cxx:.4g}  "
         f"cxx_in_process_ns_per_sample={cxx_here:.4g}  ratio={ratio:.3g}  "
         f"target<={TARGET}  samples_per_s={1e9 / batch:.4g}"),
        (f"python/flat_state_out ({n} samples, out=)", f"{into * n / 1e6:.4g} ms",
         f"ns_per_sample={into:.4g}  ratio={into / min(cxx, cxx_here):.3g}"),
        (f"python/flat_inputs_batch ({n} samples, lean map)", f"{lean * n / 1e6:.4g} ms",
         f"ns_per_sample={lean:.4g}  cxx_ns_per_sample={cxx_lean:.4g}  "
         f"ratio={lean / cxx_lean:.3g}  samples_per_s={1e9 / lean:.4g}"),
    ]
    w0 = max(len(r[0]) for r in rows)
    w1 = max(len(r[1]) for r in rows)
    for r in rows:
        print(f"{r[0]:<{w0}}  {r[1]:>{w1}}  {r[2]}")
    if ratio > TARGET:
        print(f"python/flat_state_batch: {ratio:.3g}x the C++ time per sample, over the "
              f"target {TARGET}x", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
