#!/usr/bin/env python3
"""The main job's comparison table for README.md and docs/report.md, from a real run's
summary.json (`bash scripts/run-default.sh` writes results/TEST-1-report/summary.json), in the
model's english units. Prints the table; with --write, replaces the table that starts with
"| design |" in README.md and docs/report.md by it. No third-party modules.

Usage: python3 scripts/readme-table.py [results/TEST-1-report/summary.json] [--write]
"""
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
INCH, POUND, PSI = 0.0254, 4.4482216152605, 6894.757293168361
TITLES = {"unmodified": "unmodified", "static_optimum": "static optimum", "dynamic_optimum": "dynamic optimum",
          "robust_optimum": "robust optimum"}


def g(value, digits=4):
    return f"{value:.{digits}g}"


def relief(r):
    if r["shape"] == "none" or r["amount_m"] == 0:
        return "none"
    return f"{r['shape']} from {r['start_roll_deg']:.2f}°, {r['amount_m'] / INCH:.6f} in"


def table(s):
    band = s["speed_band_rpm"]
    torque_lbin = s["torque_Nm"] / (POUND * INCH)
    header = ["design", "pinion relief", "gear relief", f"PTP STE at {torque_lbin:.0f} lb·in",
              f"max dynamic load factor (max tooth load / W), {band[0]:.0f}–{band[-1]:.0f} rpm",
              "max dynamic tooth load; fillet stress, pinion / gear",
              f"duty-cycle PTP STE, p95 of {s['robust']['tolerances']['samples']} samples"]
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    for key, d in s["designs"].items():
        loss = [f"{rpm:.0f}" for rpm, lost in zip(band, d["band_contact_loss"]) if lost]
        worst = f"{d['max_dynamic_load_factor']:.3f} ({d['worst_speed_rpm']:.0f} rpm" + (
            f", contact loss at {loss[0]}–{loss[-1]} rpm)" if loss else ")")
        cost = d["cost"]
        fillet = cost["max_dynamic_fillet_stress_Pa"]
        carries = (f"{cost['max_dynamic_tooth_load_N'] / POUND:.1f} lb; {fillet['pinion'] / PSI:.0f} / "
                   f"{fillet['gear'] / PSI:.0f} psi")
        robust = s["robust"]["designs"][key]["ste"]["value"] / INCH
        mark = lambda k: " ◆" if s["verdict"].get(k) == key else ""  # noqa: E731
        lines.append(f"| {TITLES[key]} | {relief(d['pinion'])} | {relief(d['gear'])} | "
                     f"{g(d['ste_ptp_m'] / INCH)} in{mark('quietest')} | {worst}{mark('carries_least')} | "
                     f"{carries} | {g(robust)} in{mark('robust')} |")
    return "\n".join(lines)


def replace(path, text):
    lines = path.read_text(encoding="utf-8").split("\n")
    start = next(i for i, line in enumerate(lines) if line.startswith("| design |"))
    end = start
    while end < len(lines) and lines[end].startswith("|"):
        end += 1
    lines[start:end] = text.split("\n")
    path.write_text("\n".join(lines), encoding="utf-8")


def main():
    args = [a for a in sys.argv[1:] if a != "--write"]
    summary = pathlib.Path(args[0]) if args else ROOT / "results" / "TEST-1-report" / "summary.json"
    text = table(json.loads(summary.read_text(encoding="utf-8")))
    print(text)
    if "--write" in sys.argv:
        for path in (ROOT / "README.md", ROOT / "docs" / "report.md"):
            replace(path, text)


main()
