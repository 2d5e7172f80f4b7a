"""Figures of the robustness campaign (tools/robustness.py): Monte Carlo histograms, time plots of the nominal
runs, of each sensing case and of the worst Monte Carlo plants; C1, C2 and mode 4 side by side."""

import pathlib
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import robust_metrics as RM  # noqa: E402

DPI = 100
COL = {1: "tab:blue", 2: "tab:red", 4: "tab:green"}
NAME = {1: "C1", 2: "C2", 4: "M4 (baseline)"}
STYLE = {1: "-", 2: "-.", 4: "--"}
MASTERS = ("gauss-seidel", "jacobi")


def _save(fig, path, title):
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def _kept(records, set_, group, case):
    """{(mode, master): signals} of the kept runs of one group."""
    out = {}
    for r in records:
        c = r["config"]
        if c["set"] == set_ and c["group"] == group and c["case"] == case and r["signals"] is not None:
            out[c["mode"], c["master"]] = r["signals"]
    return out


def _err_mm(d):
    return (d["x"] - d["x_d"]) * 1e3


def _legend(ax):
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, framealpha=0.9, loc="best")


def fig_nominal(records, path):
    runs = _kept(records, "nominal", "ideal", 1)
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.4), sharex=True, squeeze=False)
    for j, master in enumerate(MASTERS):
        a, b = axes[0, j], axes[1, j]
        for mode in (1, 2, 4):
            d = runs.get((mode, master))
            if d is None:
                continue
            rms = RM.rms_error(d, *RM.RMS_WINDOW) * 1e3
            a.plot(
                d["t"],
                _err_mm(d),
                STYLE[mode],
                color=COL[mode],
                lw=1.0,
                label=f"{NAME[mode]}, RMS [2,7] s {rms:.3f} mm",
            )
            b.plot(d["t"], d["F_hat"] / 1e3, STYLE[mode], color=COL[mode], lw=1.0, label=f"$\\hat F$, {NAME[mode]}")
        d = next((runs[k] for k in runs if k[1] == master), None)
        if d is not None:
            band = RM.LOAD_BAND * 32.0
            b.fill_between(
                d["t"],
                d["F_ext"] / 1e3 - band,
                d["F_ext"] / 1e3 + band,
                where=d["t"] >= 2.0 - 1e-9,
                color="0.5",
                alpha=0.2,
                lw=0,
                label="true load $\\pm$5 % of 32 kN",
            )
            b.plot(d["t"], d["F_ext"] / 1e3, "k:", lw=1.2, label="true load $F_{ext}$")
        a.set_title(master, fontsize=9)
        a.set_ylabel("$x - x_d$ (mm)")
        b.set_ylabel("force (kN)")
        b.set_xlabel("time t (s)")
        b.set_ylim(-45, 10)
        _legend(a)
        _legend(b)
    return _save(fig, path, "Nominal Case 1 (ideal sensors): tracking error and load estimate")


def fig_sensing(records, group, path):
    runs = _kept(records, "sensing", group, 1)
    h0, h1 = RM.HOLD[1]
    fig, axes = plt.subplots(3, 2, figsize=(11, 8.0), squeeze=False)
    for j, master in enumerate(MASTERS):
        a, b, c = axes[:, j]
        for mode in (1, 2, 4):
            d = runs.get((mode, master))
            if d is None:
                continue
            w = RM.window(d, h0 - 0.5, h1)
            p2p = RM.peak_to_peak(d, "x", h0, h1) * 1e6
            tv = RM.tv_rate(d, "u_v1", h0, h1)
            a.plot(
                d["t"],
                _err_mm(d),
                STYLE[mode],
                color=COL[mode],
                lw=0.9,
                label=f"{NAME[mode]}, RMS(x - x_d) [2,7] s {RM.rms_error(d, *RM.RMS_WINDOW) * 1e3:.3f} mm",
            )
            b.plot(
                d["t"][w],
                (d["x"][w] - d["x_d"][w]) * 1e6,
                STYLE[mode],
                color=COL[mode],
                lw=0.9,
                label=f"{NAME[mode]}, p2p {p2p:.1f} um",
            )
            c.plot(
                d["t"][w],
                d["u_v1"][w],
                STYLE[mode],
                color=COL[mode],
                lw=0.9,
                label=f"{NAME[mode]}, TV/len {tv:.3g} 1/s",
            )
        for ax in (b, c):
            ax.axvspan(h0, h1, color="0.5", alpha=0.12, lw=0)
        a.set_title(master, fontsize=9)
        a.set_ylabel("$x - x_d$ (mm)")
        b.set_ylabel("hold: true $x - x_d$ (um)")
        c.set_ylabel("hold: $u_{v1}$")
        c.set_xlabel("time t (s)")
        for ax in (a, b, c):
            _legend(ax)
    spec = next(
        (r["config"]["sensor"] for r in records if r["config"]["set"] == "sensing" and r["config"]["group"] == group),
        {},
    )
    return _save(fig, path, f"Sensing {group} ({_spec_text(spec)}), Case 1; shaded: the hold window")


def _spec_text(spec):
    parts = []
    if spec.get("x_quant"):
        parts.append(f"x quantized {spec['x_quant'] * 1e6:g} um")
    if spec.get("x_noise"):
        parts.append(f"x noise {spec['x_noise'] * 1e6:g} um")
    if spec.get("p_noise"):
        parts.append(f"P noise {spec['p_noise'] / 1e6:g} MPa")
    v = spec.get("velocity", "measured")
    parts.append(
        {
            "measured": "x_dot measured",
            "difference": "x_dot = difference of x",
            "unused": "no x_dot (velocity_source 2)",
        }[v]
        + (f" + {spec['v_noise'] * 1e3:g} mm/s noise" if spec.get("v_noise") else "")
    )
    parts.append(f"delay {spec.get('delay', 0)}")
    return ", ".join(parts)


def fig_group(records, set_, group, path, title, curves, ylabel, hlines=()):
    """Rows: the cases of one group; columns: the masters; one curve per controller (curves(d) -> y)."""
    cases = sorted(
        {r["config"]["case"] for r in records if r["config"]["set"] == set_ and r["config"]["group"] == group}
    )
    fig, axes = plt.subplots(len(cases), 2, figsize=(11, 2.6 * len(cases) + 0.8), squeeze=False)
    for i, case in enumerate(cases):
        runs = _kept(records, set_, group, case)
        for j, master in enumerate(MASTERS):
            ax = axes[i, j]
            for mode in (1, 2, 4):
                d = runs.get((mode, master))
                if d is not None:
                    ax.plot(d["t"], curves(d), STYLE[mode], color=COL[mode], lw=0.9, label=NAME[mode])
            for y, lab in hlines:
                ax.axhline(y, color="0.3", ls=":", lw=1.0, label=lab)
            ax.set_title(f"Case {case}, {master}", fontsize=9)
            ax.set_ylabel(ylabel)
            _legend(ax)
        axes[-1, 0].set_xlabel("time t (s)")
        axes[-1, 1].set_xlabel("time t (s)")
    return _save(fig, path, title)


def fig_worst(case, plant_index, runs, plant, path, assumed):
    fig, axes = plt.subplots(3, 1, figsize=(9, 8.0), sharex=True, squeeze=False)
    a, b, c = axes[:, 0]
    for mode in (1, 2, 4):
        d = runs.get(mode)
        if d is None:
            continue
        extra = (
            f"RMS [2,7] s {RM.rms_error(d, *RM.RMS_WINDOW) * 1e3:.2f} mm"
            if case == 1
            else f"final |x - 0.5 m| {abs(d['x'][-1] - 0.5) * 1e3:.3f} mm"
        )
        a.plot(d["t"], _err_mm(d), STYLE[mode], color=COL[mode], lw=0.9, label=f"{NAME[mode]}, {extra}")
        b.plot(d["t"], d["P1"] / 1e6, STYLE[mode], color=COL[mode], lw=0.9, label=f"P1, {NAME[mode]}")
        b.plot(d["t"], d["P2"] / 1e6, STYLE[mode], color=COL[mode], lw=0.9, alpha=0.5, label=f"P2, {NAME[mode]}")
        c.plot(d["t"], d["u_v1"], STYLE[mode], color=COL[mode], lw=0.8, label=f"$u_{{v1}}$, {NAME[mode]}")
    b.axhline(RM.P_HIGH / 1e6, color="0.3", lw=0.8, ls=":", label="0.9 Ps")
    a.set_ylabel("$x - x_d$ (mm)")
    b.set_ylabel("pressure (MPa)")
    c.set_ylabel("$u_{v1}$")
    c.set_xlabel("time t (s)")
    for ax in (a, b, c):
        _legend(ax)
    desc = ", ".join(
        f"{k} x{v / assumed[k]:.2f}"
        if k in assumed
        else (f"{k} {v * 1e3:.1f} ms" if k == "tau_spool" else f"{k} {v:.3g}")
        for k, v in plant.items()
    )
    return _save(
        fig,
        path,
        f"Worst Monte Carlo plant of Case {case} (plant {plant_index}) under C1; "
        f"factors on the controller's assumed values:\n{desc}",
    )


def fig_histograms(records, path):
    mc = RM.mc_table(records)
    plants = sorted({p for p, _, _ in mc})
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.0), squeeze=False)

    def vals(case, mode, f):
        return np.array([f(mc[p, case, mode]) for p in plants if mc.get((p, case, mode)) is not None], dtype=float)

    def peak(mode):
        both = [p for p in plants if mc.get((p, 1, mode)) is not None and mc.get((p, 3, mode)) is not None]
        return np.array([max(mc[p, 1, mode]["P_max"], mc[p, 3, mode]["P_max"]) for p in both], dtype=float)

    panels = [
        (
            axes[0, 0],
            "Case 1 RMS(x - x_d) over [2, 7] s (mm)",
            lambda mode: vals(1, mode, lambda m: m["rms_e"]) * 1e3,
            [(RM.MC_RMS_P95 * 1e3, "p95 target"), (RM.MC_RMS_WORST * 1e3, "worst target")],
        ),
        (
            axes[0, 1],
            "peak chamber pressure, Cases 1 and 3 (MPa)",
            lambda mode: peak(mode) / 1e6,
            [(RM.P_HIGH / 1e6, "0.9 Ps")],
        ),
        (
            axes[1, 0],
            "Case 3: time from which within 0.5 mm of 0.5 m (s; > 4 = never)",
            lambda mode: np.minimum(vals(3, mode, lambda m: m["settle"]), 4.2),
            [(RM.MC_SETTLE_BY, "target 2.5 s")],
        ),
        (
            axes[1, 1],
            "Case 1 final |F_hat - F_ext| / 32 kN (%)",
            lambda mode: vals(1, mode, lambda m: m["load_final_err"]) * 100,
            [(RM.MARGIN_LOAD_FINAL * 100, "10 %")],
        ),
    ]
    for ax, title, get, lines in panels:
        data = {mode: get(mode) for mode in (1, 2, 4)}
        allv = np.concatenate([v for v in data.values() if len(v)]) if any(len(v) for v in data.values()) else []
        if len(allv):
            bins = np.linspace(np.min(allv), np.max(allv) + 1e-12, 26)
            for mode, v in data.items():
                if len(v):
                    ax.hist(
                        v,
                        bins=bins,
                        histtype="step",
                        lw=1.4,
                        color=COL[mode],
                        ls=STYLE[mode],
                        label=f"{NAME[mode]} (n = {len(v)})",
                    )
        for (x, lab), color in zip(lines, ("0.2", "tab:purple")):
            ax.axvline(x, color=color, ls=":", lw=1.2, label=lab)
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("plants")
        _legend(ax)
    return _save(fig, path, f"Plant-mismatch Monte Carlo: {len(plants)} plants, Gauss-Seidel, ideal sensors")


def make_figures(records, worst, out_dir, assumed=None):
    """Writes every figure; `worst` is {case: (plant index, {mode: signals})}; `assumed`: the controller's
    assumed plant values, to show the worst plants' parameters as factors. Returns the paths."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    if any(r["config"]["set"] == "nominal" for r in records):
        paths.append(fig_nominal(records, out_dir / "nominal_case1.png"))
    groups = []
    for r in records:
        c = r["config"]
        if c["set"] == "sensing" and c["group"] not in groups:
            groups.append(c["group"])
    for g in groups:
        paths.append(fig_sensing(records, g, out_dir / f"sensing_{g}.png"))
    for set_, group, title, curves, ylabel, hl in (
        (
            "valve",
            "tau20ms",
            "Valve dynamics, spool lag 20 ms: the lower chamber pressure",
            lambda d: np.minimum(d["P1"], d["P2"]) / 1e6,
            "min(P1, P2) (MPa)",
            [(RM.P_LOW / 1e6, "0.5 MPa")],
        ),
        (
            "margins",
            "soft400",
            "Stability margin: beta_e 0.25 GPa at 400 kg (0.5x hydraulic frequency)",
            _err_mm,
            "$x - x_d$ (mm)",
            [],
        ),
        (
            "margins",
            "soft600",
            "Stability margin: beta_e 0.4 GPa at 600 kg (0.52x hydraulic frequency)",
            _err_mm,
            "$x - x_d$ (mm)",
            [],
        ),
    ):
        if any(r["config"]["set"] == set_ and r["config"]["group"] == group for r in records):
            paths.append(fig_group(records, set_, group, out_dir / f"{set_}_{group}.png", title, curves, ylabel, hl))
    if RM.mc_table(records):
        paths.append(fig_histograms(records, out_dir / "mc_histograms.png"))
    for case, (p, runs) in sorted(worst.items()):
        plant = next(
            r["config"]["plant"] for r in records if r["config"]["set"] == "mc" and r["config"]["plant_index"] == p
        )
        paths.append(fig_worst(case, p, runs, plant, out_dir / f"mc_worst_case{case}.png", assumed or {}))
    return paths


BEGIN, END = "<!-- robustness-table:begin -->", "<!-- robustness-table:end -->"


def insert_table(doc, md, n_runs, quick):
    """Replaces the generated table between the markers of docs/robustness.md."""
    doc = pathlib.Path(doc)
    text = doc.read_text()
    if BEGIN not in text or END not in text:
        raise ValueError(f"{doc} lacks the markers {BEGIN} ... {END}")
    what = "quick subset" if quick else "full campaign"
    block = f"{BEGIN}\n_Generated by `tools/robustness.py --docs` ({what}, {n_runs} runs)._\n\n{md}{END}"
    doc.write_text(re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda _: block, text, flags=re.S))
