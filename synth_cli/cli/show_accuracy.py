"""The accuracy block of `synth show --structure` (tasks with `accuracy:`)."""

from __future__ import annotations

import numpy as np


def accuracy_detail(rep) -> dict:
    """JSON form of an AccuracyReport (worst values, per-joint frequencies)."""
    w = rep.worst_sample
    return {"max_deviation_m": float(rep.deviation_m[w]), "worst_sample": int(w),
            "gear_m_at_worst": float(rep.gear_m[w]), "link_m_at_worst": float(rep.link_m[w]),
            "max_gear_m": float(rep.gear_m.max()), "max_link_m": float(rep.link_m.max()),
            "max_payload_deviation_m": float(rep.payload_m.max()),
            "tool_stiffness_n_per_mm": rep.tool_stiffness_n_m / 1000,
            "weakest_direction": [float(x) for x in rep.weakest_direction],
            "natural_frequency_hz": [None if not np.isfinite(f) else float(f)
                                     for f in rep.natural_frequency_hz],
            "encoder_error_m": rep.encoder_error_m, "backlash_m": rep.backlash_m,
            "backlash_share": rep.backlash_share}


def accuracy_lines(rep) -> list[str]:
    d = accuracy_detail(rep)
    freq = ", ".join("-" if f is None else f"{f:.1f}" for f in d["natural_frequency_hz"])
    return [f"  accuracy: max deviation {d['max_deviation_m'] * 1e3:.3f} mm at sample "
            f"{d['worst_sample']} (gears {d['gear_m_at_worst'] * 1e3:.3f}, links "
            f"{d['link_m_at_worst'] * 1e3:.3f} mm there; max gears "
            f"{d['max_gear_m'] * 1e3:.3f}, links {d['max_link_m'] * 1e3:.3f} mm)",
            f"  accuracy: payload-induced {d['max_payload_deviation_m'] * 1e3:.3f} mm; tool "
            f"stiffness {d['tool_stiffness_n_per_mm']:.1f} N/mm along "
            f"[{', '.join(f'{x:.2f}' for x in d['weakest_direction'])}] at the worst sample",
            f"  accuracy: natural frequency per joint (Hz) {freq}",
            f"  accuracy: encoder error {d['encoder_error_m'] * 1e6:.1f} um; backlash "
            f"{d['backlash_m'] * 1e3:.3f} mm ({100 * d['backlash_share']:.0f} % of deviation "
            f"+ backlash)"]
