#!/usr/bin/env python3
"""Draws docs/relief-shapes.svg: the three tip-relief shapes of models/modification.cpp
(TipRelief::at) and the fitted shape's centred blend (models/fitted_profile.hpp), from their
equations. Run: python3 scripts/relief-shapes-figure.py (no third-party modules)."""
import math
import pathlib

W, H = 760, 360
L, R, T, B = 70, 310, 30, 60  # margins: the legend on the right
PW, PH = W - L - R, H - T - B


def x_of(u):  # u from -0.15 to 1.05 across the plot
    return L + (u + 0.15) / 1.2 * PW


def y_of(d):  # deviation / C_a from 0 to 1.1
    return T + PH - d / 1.1 * PH


def ramp(x, w):  # the fitted shape's centred C¹ blend
    s = x + w / 2
    if s <= 0:
        return 0.0
    return s * s / (2 * w) if s < w else x


shapes = [
    ("linear: δ = C_a·u", "#1f77b4", "", lambda u: u),
    ("parabolic1: δ = C_a·u²", "#d62728", "", lambda u: u * u),
    ("parabolic2: δ = C_a·(1 − √(1 − u))", "#2ca02c", "", lambda u: 1 - math.sqrt(1 - u)),
    ("fitted, p = 1, blend w = 0.1", "#7f7f7f", "6 4", lambda u: ramp(u, 0.1) / ramp(1.0, 0.1)),
]

out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       f'<rect width="{W}" height="{H}" fill="white"/>']
# Axes and grid.
for d in (0, 0.25, 0.5, 0.75, 1.0):
    out.append(f'<line x1="{L}" y1="{y_of(d):.1f}" x2="{L + PW}" y2="{y_of(d):.1f}" stroke="#ddd"/>')
    out.append(f'<text x="{L - 8}" y="{y_of(d) + 4:.1f}" text-anchor="end">{d:g}</text>')
for u in (0, 0.25, 0.5, 0.75, 1.0):
    out.append(f'<line x1="{x_of(u):.1f}" y1="{T}" x2="{x_of(u):.1f}" y2="{T + PH}" stroke="#ddd"/>')
    out.append(f'<text x="{x_of(u):.1f}" y="{T + PH + 16}" text-anchor="middle">{u:g}</text>')
out.append(f'<rect x="{L}" y="{T}" width="{PW}" height="{PH}" fill="none" stroke="black"/>')
out.append(f'<text x="{L + PW / 2}" y="{H - 22}" text-anchor="middle">u = (ε − ε_s)/(ε_tip − ε_s): '
           '0 at the start of relief (d_Ca), 1 at the tip</text>')
out.append(f'<text x="18" y="{T + PH / 2}" text-anchor="middle" transform="rotate(-90 18 {T + PH / 2})">'
           'δ / C_a (material removed)</text>')
for name, colour, dash, f in shapes:
    pts = []
    for i in range(241):
        u = -0.15 + 1.2 * i / 240
        if u > 1.0 and "fitted" not in name:
            d = 1.0  # the drawn shapes hold C_a past the tip
        elif "fitted" in name:
            d = f(u)
        else:
            d = 0.0 if u <= 0 else f(min(u, 1.0))
        pts.append(f"{x_of(u):.1f},{y_of(d):.1f}")
    extra = f' stroke-dasharray="{dash}"' if dash else ""
    out.append(f'<polyline points="{" ".join(pts)}" fill="none" stroke="{colour}" stroke-width="2"{extra}/>')
for i, (name, colour, dash, _) in enumerate(shapes):
    y = T + 14 + 20 * i
    extra = f' stroke-dasharray="{dash}"' if dash else ""
    out.append(f'<line x1="{L + PW + 10}" y1="{y}" x2="{L + PW + 34}" y2="{y}" stroke="{colour}" stroke-width="2"{extra}/>')
    out.append(f'<text x="{L + PW + 38}" y="{y + 4}" font-size="11">{name}</text>')
out.append("</svg>")
path = pathlib.Path(__file__).resolve().parent.parent / "docs" / "relief-shapes.svg"
path.write_text("\n".join(out) + "\n", encoding="utf-8")
print(path)
