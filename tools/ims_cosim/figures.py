"""Figures 4-10 of the paper from run dicts of `ims_cosim.run` (matplotlib, Agg backend, one PNG per figure).

`make_figures(runs, out_dir, title_suffix="")` takes {(case, mode): run dict} of one master and returns the
paths written.
"""

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import metrics as M  # noqa: E402

DPI = 100
COL = {"ref": "k", "plan": "tab:green", 1: "tab:blue", 2: "tab:red", 3: "tab:orange", "load": "0.3"}
NAME = {1: "C1", 2: "C2", 3: "C3"}


def _fig(nrows=1, height=4.2, **kw):
    fig, axes = plt.subplots(nrows, 1, figsize=(8.0, height), sharex=kw.pop("sharex", True), squeeze=False, **kw)
    return fig, axes[:, 0]


def _finish(fig, axes, title, path, legend_loc="best"):
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc=legend_loc, fontsize=8, framealpha=0.9)
    axes[-1].set_xlabel("time t (s)")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def _vlines(ax, times, label=None):
    for i, tv in enumerate(times):
        ax.axvline(tv, color="0.6", lw=0.8, ls=":", label=label if i == 0 else None)


def fig04(r, path, sfx):
    c1, c2 = r[1, 1], r[1, 2]
    fig, (a, b) = _fig(2, 6.0)
    a.plot(c1["t"], c1["x_d"], color=COL["ref"], ls="--", lw=1.2, label="$x_d$ (reference)")
    a.plot(c1["t"], c1["x"], color=COL[1], lw=1.2, label="$x$, C1")
    a.plot(c2["t"], c2["x"], color=COL[2], lw=1.0, ls="-.", label="$x$, C2")
    a.set_ylabel("position (m)")
    _vlines(a, [M.T_LOAD], "load step -32 kN")
    b.plot(
        c1["t"],
        c1["z1"] * 1e3,
        color=COL[1],
        lw=1.0,
        label=f"$z_1$, C1 (RMS [2,7] s {M.rms(c1, 'z1', *M.RMS_WINDOW) * 1e3:.2f} mm)",
    )
    b.plot(
        c2["t"],
        c2["z1"] * 1e3,
        color=COL[2],
        lw=1.0,
        label=f"$z_1$, C2 (RMS [2,7] s {M.rms(c2, 'z1', *M.RMS_WINDOW) * 1e3:.2f} mm)",
    )
    b.axvspan(*M.NEG_LOAD_WINDOW, color="tab:purple", alpha=0.08, label="assisting (negative) load")
    _vlines(b, [M.T_LOAD])
    b.set_ylabel("tracking error $z_1 = x - x_r$ (mm)")
    return _finish(fig, [a, b], f"Fig. 4 - Case 1: position tracking, C1 vs C2{sfx}", path)


def fig05(r, path, sfx):
    c1, c2 = r[1, 1], r[1, 2]
    fig, (a,) = _fig(1, 4.4)
    t = c1["t"]
    band = M.LOAD_BAND * M.F_LOAD / 1e3
    a.fill_between(
        t,
        c1["F_ext"] / 1e3 - band,
        c1["F_ext"] / 1e3 + band,
        where=t >= M.T_LOAD - M.EPS_T,
        color="0.5",
        alpha=0.2,
        lw=0,
        label="true load $\\pm$5 % of 32 kN",
    )
    a.plot(t, c1["F_ext"] / 1e3, color=COL["ref"], ls="--", lw=1.4, label="$F_{ext}$ (true load)")
    a.plot(t, c1["F_hat"] / 1e3, color=COL[1], lw=1.3, label="$\\hat F$, C1 (adaptive)")
    a.plot(c2["t"], c2["F_hat"] / 1e3, color=COL[2], lw=1.0, ls="-.", label="$\\hat F$, C2 (no adaptation)")
    te = M.load_entry_time(c1)
    if np.isfinite(te):
        a.axvline(
            M.T_LOAD + te, color=COL[1], lw=0.8, ls=":", label=f"C1 enters the 5 % band {te:.2f} s after the step"
        )
    a.set_ylabel("force (kN)")
    a.set_ylim(-45, 10)
    return _finish(fig, [a], f"Fig. 5 - Case 1: real-time estimate of the load{sfx}", path)


def _positions(ax, c1, c3, ref_lw, ref_label):
    """Reference, C1's plan, and the positions of C1 and C3 (Figs. 6 and 9)."""
    ax.plot(c1["t"], c1["x_d"], color=COL["ref"], ls="--", lw=ref_lw, label=ref_label)
    ax.plot(c1["t"], c1["x_r"], color=COL["plan"], lw=3.2, alpha=0.45, label="$x_r$, C1 (constrained plan)")
    ax.plot(c1["t"], c1["x"], color=COL[1], lw=1.0, label="$x$, C1")
    ax.plot(c3["t"], c3["x"], color=COL[3], lw=1.0, ls="-.", label="$x$, C3")
    ax.set_ylabel("position (m)")


def fig06(r, path, sfx):
    c1, c3 = r[2, 1], r[2, 3]
    fig, axes = _fig(2, 6.4, sharex=False)
    for ax in axes:
        _positions(ax, c1, c3, 1.0, "$x_d$ (reference, with dither)")
    axes[1].set_xlim(1.7, 2.7)
    axes[1].set_ylim(0.09, 0.33)
    axes[1].set_title("zoom on the first velocity jump (t = 1.8 s)", fontsize=9)
    axes[0].set_xlabel("time t (s)")
    return _finish(fig, axes, f"Fig. 6 - Case 2: position tracking, C1 vs C3{sfx}", path)


def _limits(ax, v):
    ax.axhline(v, color="tab:purple", lw=0.9, ls="--", label=f"constraint $\\pm${v} m/s")
    ax.axhline(-v, color="tab:purple", lw=0.9, ls="--")


def fig07(r, path, sfx):
    c1, c3 = r[2, 1], r[2, 3]
    fig, (a,) = _fig(1, 4.8)
    t = c1["t"]
    a.plot(
        t[1:],
        np.diff(c1["x_d"]) / np.diff(t),
        color="0.75",
        lw=0.7,
        label="$\\Delta x_d/\\Delta t$ (reference incl. dither; spikes clipped)",
    )
    a.plot(t, c1["x_d_dot"], color=COL["ref"], ls="--", lw=1.0, label="$\\dot x_d$ (reference)")
    a.plot(t, c1["x_r_dot"], color=COL["plan"], lw=3.2, alpha=0.45, label="$\\dot x_r$, C1 (constrained plan)")
    a.plot(t, c1["x_dot"], color=COL[1], lw=1.0, label="$\\dot x$, C1")
    a.plot(c3["t"], c3["x_dot"], color=COL[3], lw=0.9, alpha=0.9, label="$\\dot x$, C3")
    _limits(a, M.V_MAX)
    a.set_ylim(-1.3, 1.3)
    a.set_ylabel("velocity (m/s)")
    return _finish(fig, [a], f"Fig. 7 - Case 2: velocities, C1 vs C3{sfx}", path, "upper right")


def fig08(r, path, sfx):
    c1, c3 = r[2, 1], r[2, 3]
    fig, axes = _fig(2, 6.4)
    for ax, p, lab in zip(axes, ("P1", "P2"), ("head-side chamber $P_1$", "rod-side chamber $P_2$")):
        ax.plot(c3["t"], c3[p] / 1e6, color=COL[3], lw=0.8, label=f"{p}, C3")
        ax.plot(c1["t"], c1[p] / 1e6, color=COL[1], lw=1.4, label=f"{p}, C1")
        ax.axhline(M.PS / 1e6, color="tab:red", lw=0.8, ls="--", label="supply $P_s$ = 20 MPa")
        ax.axhline(M.P_MIN / 1e6, color="tab:purple", lw=0.8, ls="--", label="cavitation floor 0.02 MPa")
        _vlines(ax, M.JUMPS, "velocity jumps")
        ax.set_ylabel(f"{lab} (MPa)")
        ax.set_ylim(-1, 21.5)
    return _finish(fig, axes, f"Fig. 8 - Case 2: chamber pressures, C1 vs C3{sfx}", path)


def fig09(r, path, sfx):
    c1, c3 = r[3, 1], r[3, 3]
    fig, axes = _fig(2, 6.4, sharex=False)
    for ax in axes:
        _positions(ax, c1, c3, 1.2, "$x_d$ (reference, 0.6 m/s cruise)")
    axes[1].axhspan(
        M.X_TARGET - M.SETTLE_TOL, M.X_TARGET + M.SETTLE_TOL, color="0.5", alpha=0.2, label="target $\\pm$0.5 mm"
    )
    ts = M.settle_time(c1)
    if np.isfinite(ts):
        axes[1].axvline(ts, color=COL[1], lw=0.8, ls=":", label=f"C1 within 0.5 mm from {ts:.3f} s")
    axes[1].set_xlim(1.8, 2.8)
    axes[1].set_ylim(0.485, 0.505)
    axes[1].set_title("zoom on the arrival at 0.5 m", fontsize=9)
    axes[0].set_xlabel("time t (s)")
    return _finish(fig, axes, f"Fig. 9 - Case 3: position tracking, C1 vs C3{sfx}", path)


def fig10(r, path, sfx):
    c1, c3 = r[3, 1], r[3, 3]
    fig, (a,) = _fig(1, 4.6)
    a.plot(c1["t"], c1["x_d_dot"], color=COL["ref"], ls="--", lw=1.2, label="$\\dot x_d$ (reference)")
    a.plot(c1["t"], c1["x_r_dot"], color=COL["plan"], lw=3.2, alpha=0.45, label="$\\dot x_r$, C1 (constrained plan)")
    a.plot(c1["t"], c1["x_dot"], color=COL[1], lw=1.0, label=f"$\\dot x$, C1 (max {M.max_abs(c1, 'x_dot'):.3f} m/s)")
    a.plot(
        c3["t"],
        c3["x_dot"],
        color=COL[3],
        lw=1.0,
        ls="-.",
        label=f"$\\dot x$, C3 (max {M.max_abs(c3, 'x_dot'):.3f} m/s)",
    )
    a.axhline(M.V_MAX, color="tab:purple", lw=1.0, ls="--", label=f"velocity limit {M.V_MAX} m/s")
    a.set_ylabel("velocity (m/s)")
    a.set_ylim(-0.05, 0.7)
    return _finish(fig, [a], f"Fig. 10 - Case 3: velocities, C1 vs C3{sfx}", path)


FIGURES = [
    ("fig04_case1_positions.png", fig04),
    ("fig05_case1_load_estimate.png", fig05),
    ("fig06_case2_positions.png", fig06),
    ("fig07_case2_velocities.png", fig07),
    ("fig08_case2_pressures.png", fig08),
    ("fig09_case3_positions.png", fig09),
    ("fig10_case3_velocities.png", fig10),
]


def make_figures(runs, out_dir, title_suffix=""):
    """Writes Figures 4-10 from {(case, mode): run dict} into out_dir; returns the list of paths."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [fn(runs, out_dir / name, title_suffix) for name, fn in FIGURES]


def compact_copy(src, dst, colors=64):
    """Writes a palette (64-colour) copy of a PNG, about 4x smaller, for committing (docs/figures)."""
    from PIL import Image  # a dependency of matplotlib

    dst = pathlib.Path(dst)
    dst.parent.mkdir(parents=True, exist_ok=True)
    with Image.open(src) as im:
        im.convert("RGB").quantize(colors=colors).save(dst, optimize=True)
    return dst
