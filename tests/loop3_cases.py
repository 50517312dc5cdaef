"""Shared cases for the loop-3 tests: smooth trajectories, small stacks, hand-made catalogs."""

from __future__ import annotations

import numpy as np

from synth_cli.catalog import (Catalogs, Gear, GearType, LinearDrive, LinearDriveType, Material,
                               Motor, TubeSet)


def sine_trajectory(n, n_samples, amp, period_s=1.5, offset=None, phase=None):
    t = np.linspace(0.0, period_s, n_samples)
    w = 2 * np.pi / period_s
    amp = np.broadcast_to(np.asarray(amp, dtype=float), (n,))
    ph = np.zeros(n) if phase is None else np.asarray(phase, dtype=float)
    arg = w * t[:, None] + ph
    q = amp * np.sin(arg) + (0.0 if offset is None else np.asarray(offset, dtype=float))
    return t, q, amp * w * np.cos(arg), -amp * w * w * np.sin(arg)


def motor(name="m", rated=1.0, peak=3.0, speed=500.0, inertia=1e-5, mass=0.5):
    return Motor(name, "test", rated, peak, speed, inertia, mass, "hand-made test part")


def gear(name="g", ratio=50.0, rated=50.0, peak=100.0, speed=800.0, inertia=1e-6, eta=0.8,
         mass=0.4):
    return Gear(name, GearType.STRAIN_WAVE, ratio, rated, peak, 2 * peak, speed, inertia, eta,
                mass, "hand-made test part")


def linear(name="l", lead=0.01, rated=1000.0, peak=2000.0, speed=1.0, eta=0.9, mass=1.0,
           inertia=1e-6):
    return LinearDrive(name, LinearDriveType.BALL_SCREW, lead, rated, peak, speed, eta, mass,
                       inertia, "hand-made test part")


def catalogs(motors=(), gears=(), linear_drives=(), od=(0.04,), wall=(0.002,),
             density=2700.0, yield_pa=276e6):
    return Catalogs(tuple(motors), tuple(gears), tuple(linear_drives),
                    TubeSet(tuple(od), tuple(wall),
                            (Material("Al 6061-T6", density, yield_pa, "hand-made test material"),)))
