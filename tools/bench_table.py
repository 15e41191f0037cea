#!/usr/bin/env python3
"""Prints the README's performance tables from raster_bench's JSON output.

build/bin/raster_bench --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_out=bench.json
python3 tools/bench_table.py bench.json
"""
import json
import sys

ISAS = ["scalar", "sse4", "avx2", "avx512"]


def medians(path):
    runs = json.load(open(path))["benchmarks"]
    out = {}
    for run in runs:
        if run.get("aggregate_name") == "median":
            out[run["run_name"]] = run
    return out


def cell(runs, name, key, scale=1.0, fmt="{:.0f}"):
    run = runs.get(name)
    return fmt.format(run[key] * scale) if run and key in run else "n/a"


def main():
    runs = medians(sys.argv[1])
    print("Shading, Mpix/s on one core (x = speed-up over scalar):\n")
    print("| mode | lights | " + " | ".join(ISAS) + " |")
    print("|---|---|" + "---:|" * len(ISAS))
    for mode in ["flat", "gouraud", "phong", "blinn_phong"]:
        for lights in [1, 4, 8]:
            base = runs.get(f"shade/{mode}/lights:{lights}/scalar", {}).get("Mpix/s")
            cells = []
            for isa in ISAS:
                run = runs.get(f"shade/{mode}/lights:{lights}/{isa}")
                if not run:
                    cells.append("n/a")
                    continue
                v = run["Mpix/s"]
                cells.append(f"{v:.0f}" + (f" ({v / base:.1f}x)" if base and isa != "scalar" else ""))
            print(f"| {mode} | {lights} | " + " | ".join(cells) + " |")
    print("\nRasterization (flat shading), Mtris/s / Gpix/s on one core:\n")
    print("| triangle | " + " | ".join(ISAS) + " |")
    print("|---|" + "---:|" * len(ISAS))
    for area in [1, 4, 16, 64, 256, 4096]:
        cells = [cell(runs, f"rasterize/area:{area}/{isa}", "Mtris/s", fmt="{:.2f}") + " / " +
                 cell(runs, f"rasterize/area:{area}/{isa}", "Gpix/s", fmt="{:.3f}") for isa in ISAS]
        print(f"| {area} px | " + " | ".join(cells) + " |")
    print("\nFrames at 1920x1080, one thread, ms per frame (CPU time):\n")
    print("| scene | " + " | ".join(ISAS) + " |")
    print("|---|" + "---:|" * len(ISAS))
    scenes = sorted({name.split("/")[1] for name in runs if name.startswith("frame_1080p/")})
    for scene in scenes:
        cells = [cell(runs, f"frame_1080p/{scene}/{isa}", "cpu_time", fmt="{:.1f}") for isa in ISAS]
        print(f"| {scene} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
