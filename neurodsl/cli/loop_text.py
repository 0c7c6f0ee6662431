"""How ``neurodsl summary`` prints a closed-loop run: gait, legs, CPG, strides, and the strides beside
a kinematics target."""

from __future__ import annotations

import typer

__all__ = ["print_loop_summary"]


def print_loop_summary(s: dict) -> None:
    """The summary of a closed-loop run as ``neurodsl summary`` prints it."""
    f = lambda v, n=3: "—" if v is None else (f"{v:.{n}g}" if isinstance(v, float) else str(v))  # noqa: E731
    typer.echo(
        f"task {s['task']}: {s['duration_s']:.1f} s, gait {s['gait']}, period {f(s['period_s'])} s, "
        f"duty factor {f(s['duty_factor'])}, speed {f(s['speed_mps'])} m/s, "
        f"real-time factor {f(s['real_time_factor'])}"
    )
    fall = s["fall"]["time_s"]
    typer.echo(
        f"  fall: {'none' if fall is None else f'at {fall:.2f} s, ' + str(s['fall']['cause'])}; "
        f"roll {_span(s['roll_range_deg'])} deg, pitch {_span(s['pitch_range_deg'])} deg"
    )
    typer.echo(
        "  Hildebrand lags (re LH): "
        + ", ".join(f"{k} {f(v, 2)}" for k, v in s["hildebrand_lags"].items())
        + f"; lift-off sequence {'-'.join(s['liftoff_sequence']) or '—'}"
    )
    for leg, v in s["legs"].items():
        c = s["cpg"][leg]
        po = c["pf_phase_order"]
        typer.echo(
            f"  {leg}: stance {f(v['stance_s'])} s, swing {f(v['swing_s'])} s, duty {f(v['duty_factor'])}; "
            f"RG period {f(c['rhythm'].get('period_s'))} s (cv {f(c['rhythm'].get('period_cv'), 2)})"
            + (f"; PF order ok in {po['cycles_in_order']}/{po['cycles']} cycles" if po else "")
        )
    if "kinematics" in s:
        _print_kinematics(s, f)


def _span(lo_hi) -> str:
    """A range of angles in degrees, to a tenth: ``-3.2 to 4.1`` (``—`` when there is none)."""
    if not lo_hi:
        return "—"
    lo, hi = lo_hi
    return f"{lo:.1f} to {hi:.1f}"


def _print_kinematics(s: dict, f) -> None:
    drift = s.get("lateral_drift")
    typer.echo(
        "  strides (median; flexion in deg):"
        + ("" if drift is None else f" lateral drift {100 * drift:.1f} %")
    )
    for leg, k in s["kinematics"].items():
        if not k.get("strides"):
            typer.echo(f"  {leg}: no complete stride")
            continue
        ranges = ", ".join(f"{j} {v:.0f}" for j, v in k["range_deg"].items())
        swing = ", ".join(f"{j} {v:.0f}" for j, v in k["swing_flexion_deg"].items())
        yld = ", ".join(f"{j} {v:.1f}" for j, v in k["yield_deg"].items())
        cl = "—" if k["clearance_m"] is None else f"{1000 * k['clearance_m']:.0f} mm"
        typer.echo(
            f"  {leg}: {k['strides']} strides; ranges {ranges}; flexion in swing {swing}; yield {yld}; "
            f"clearance {cl}"
        )
    if "against" in s:
        typer.echo(f"  beside the cat ({s['against']['target']}):")
        for r in s["against"]["rows"]:
            typer.echo(
                f"    {r['legs']:4s} {r['quantity']:34s} cat {f(r['cat'])}  run {f(r['run'])}  "
                f"ratio {f(r['ratio'], 2)}"
            )
