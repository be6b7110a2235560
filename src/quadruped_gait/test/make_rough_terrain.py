#!/usr/bin/env python3
"""Writes test/data/rough_slope.csv: a 5 degree slope rising along +x with smooth random bumps of up to
1 cm on top (lattice spacing 0.1 m, cosine-interpolated, fixed seed), in the simulator's CSV heightfield
format (one row per y sample from the -y edge, one column per x sample, grid centred on the origin).
Usage: make_rough_terrain.py [out.csv]   (resolution 0.02 m, 3.2 m x 1.0 m)"""
import math
import random
import sys

RES = 0.02
SIZE_X, SIZE_Y = 3.2, 1.0
SLOPE = math.radians(5.0)
AMPLITUDE = 0.01
WAVELENGTH = 0.1
SEED = 7


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "rough_slope.csv"
    nx = int(round(SIZE_X / RES)) + 1
    ny = int(round(SIZE_Y / RES)) + 1
    x_min = -0.5 * (nx - 1) * RES
    y_min = -0.5 * (ny - 1) * RES
    rng = random.Random(SEED)
    lx = int(math.ceil(SIZE_X / WAVELENGTH)) + 2
    ly = int(math.ceil(SIZE_Y / WAVELENGTH)) + 2
    lattice = [[rng.uniform(0.0, AMPLITUDE) for _ in range(lx)] for _ in range(ly)]

    def blend(a, b, s):
        w = 0.5 * (1.0 - math.cos(math.pi * s))
        return a + (b - a) * w

    with open(out, "w") as f:
        for iy in range(ny):
            y = y_min + iy * RES
            row = []
            for ix in range(nx):
                x = x_min + ix * RES
                u = (x - x_min) / WAVELENGTH
                v = (y - y_min) / WAVELENGTH
                i, j = int(u), int(v)
                su, sv = u - i, v - j
                bump = blend(blend(lattice[j][i], lattice[j][i + 1], su), blend(lattice[j + 1][i], lattice[j + 1][i + 1], su), sv)
                row.append("%.4f" % (x * math.tan(SLOPE) + bump))
            f.write(",".join(row) + "\n")


if __name__ == "__main__":
    main()
