#!/usr/bin/env python3
"""Writes share/ocio/luts/filmic_shoulder.spi1d, the tone curve of the
project config's `filmic` view (docs/colour.md):

    f(x) = x                                    for x <= k
    f(x) = k + (1 - k) * (1 - exp(-(x - k) / (1 - k)))   for x > k

linear below the knee k (mid grey 0.18 and everything darker unchanged),
then a soft exponential shoulder with slope 1 at the knee (C1) that
approaches display white 1 without reaching it. Sampled over scene-linear
[0, 16] (the shoulder is within 1e-6 of 1 there), linearly interpolated.
"""
import math
import pathlib

K = 0.4  # the knee, scene-linear
DOMAIN = 16.0
N = 4097


def f(x: float) -> float:
    if x <= K:
        return x
    return K + (1 - K) * (1 - math.exp(-(x - K) / (1 - K)))


out = pathlib.Path(__file__).resolve().parent.parent / "share/ocio/luts/filmic_shoulder.spi1d"
out.parent.mkdir(parents=True, exist_ok=True)
lines = ["Version 1", f"From 0.0 {DOMAIN}", f"Length {N}", "Components 1", "{"]
lines += [f"  {f(DOMAIN * i / (N - 1)):.9f}" for i in range(N)]
lines.append("}")
out.write_text("\n".join(lines) + "\n")
