#!/usr/bin/env python3
"""Draws the paper's figure types from granflow result directories (PNG and SVG).

Usage: plot_results.py [-o OUT_DIR] RESULT_DIR [RESULT_DIR ...]

Each RESULT_DIR holds profiles/{measure.json, profile_z.csv, profile_yz.csv, wall_z.csv}
and, after `granflow analyze`, summary.json, profiles/kappa_z.csv and profiles/psi_z.csv.
Several directories go on one figure, one curve each, labelled from measure.json (theta,
mu_pw, M~; and L_x, W or N where only those tell two runs apart). Zones are shaded and the
fits drawn for the first directory. Error bars come from the *_err columns. Missing
optional files just leave their figure out.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

Z_LABEL = r"$z/\langle d\rangle$"
V_LABEL = r"$v_x/\sqrt{g\langle d\rangle}$"
T_LABEL = r"$T/(g\langle d\rangle)$"
GAMMA_LABEL = r"$|\dot\gamma|\,\sqrt{\langle d\rangle/g}$"
SLIP_LABEL = r"$v_{x,w}/\sqrt{T_{xx,w}}$"
ZONE_COLOURS = {"A": "#d0e4f7", "B": "#fde0c5", "C": "#e5e5e5", "D": "#d5efd5",
                "E": "#fde0c5", "F": "#d5efd5", "plug": "#e5e5e5", "top_band": "#fde0c5",
                "bottom_band": "#fde0c5"}


def read_csv(path):
    """A CSV of the profiles contract ('#' comments, a header row) as a numpy record array."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        lines = [ln for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    if len(lines) < 2:  # the header only: no rows
        return np.zeros(0)
    data = np.genfromtxt(lines, delimiter=",", names=True, dtype=None, encoding="utf-8", autostrip=True)
    return np.atleast_1d(data)


def read_json(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def nonempty(table):
    """The table, or None when it has no row (a file with its header only draws nothing)."""
    return table if table is not None and len(table) > 0 else None


def finite(*values):
    """All given summary values are numbers (an undetermined one is null: None)."""
    return all(v is not None and math.isfinite(v) for v in values)


class Run:
    """The files of one result directory."""

    def __init__(self, root):
        prof = os.path.join(root, "profiles")
        self.root = root
        self.measure = read_json(os.path.join(prof, "measure.json")) or read_json(os.path.join(root, "measure.json")) or {}
        self.summary = read_json(os.path.join(root, "summary.json")) or {}
        self.z = read_csv(os.path.join(prof, "profile_z.csv"))
        self.yz = read_csv(os.path.join(prof, "profile_yz.csv"))
        wall = nonempty(read_csv(os.path.join(prof, "wall_z.csv")))
        if wall is not None:
            side = "both" if np.any(wall["side"] == "both") else "low"
            wall = wall[wall["side"] == side]
        self.wall = nonempty(wall)
        self.kappa = nonempty(read_csv(os.path.join(prof, "kappa_z.csv")))
        self.psi = nonempty(read_csv(os.path.join(prof, "psi_z.csv")))
        self.geometry = self.measure.get("geometry", self.summary.get("geometry", "chute"))
        self.label = run_label(self.measure, root)


def run_label(m, root):
    parts = []
    if "theta_deg" in m and m.get("geometry") == "chute":
        parts.append(r"$\theta=%g^\circ$" % m["theta_deg"])
    if "mu_pw" in m:
        parts.append(r"$\mu_{pw}=%g$" % m["mu_pw"])
    for key in ("M_tilde", "m_tilde"):
        if key in m:
            parts.append(r"$\tilde{M}=%g$" % m[key])
    if "wall_velocity" in m and m.get("geometry") == "shear_cell":
        parts.append(r"$\tilde{V}=%g$" % m["wall_velocity"])
    if m.get("method") == "contact_dynamics":
        parts.append("CD")
    elif m.get("method") == "soft_sphere" and m.get("geometry") == "shear_cell":
        parts.append("MD")
    if m.get("unsteady"):
        parts.append("unsteady")
    return ", ".join(parts) if parts else os.path.basename(os.path.normpath(root))


# measure.json keys that tell apart runs of the same theta, mu_pw and M~ (a quick run and
# the same case at the paper's size, say), with how they are shown.
TELLING_KEYS = (("lx", r"$L_x=%g$"), ("width", r"$W=%g$"), ("n_grains", r"$N=%g$"))


def tell_apart(runs):
    """Adds to labels that coincide the measure.json values that differ among those runs, or
    the directory's path when none does, so that no two curves share a legend entry."""
    groups = {}
    for r in runs:
        groups.setdefault(r.label, []).append(r)
    for same in groups.values():
        if len(same) < 2:
            continue
        extra = [[] for _ in same]
        for key, shown in TELLING_KEYS:
            values = [r.measure.get(key) for r in same]
            if len(set(map(repr, values))) > 1:
                for e, v in zip(extra, values):
                    if v is not None:
                        e.append(shown % v)
        for r, e in zip(same, extra):
            r.label += ", " + (", ".join(e) if e else os.path.normpath(r.root))


def value(q):
    return None if q is None else q.get("value")


def zone_spans(run):
    """(name, bottom, top) of the zones in summary.json."""
    zones = run.summary.get("zones", {})
    spans = []
    for name in ("A", "B", "C", "D", "E", "F", "bottom_band", "plug", "top_band"):
        zone = zones.get(name)
        if not zone:
            continue
        lo, hi = value(zone.get("bottom")), value(zone.get("top"))
        if lo is not None and hi is not None and hi > lo:
            spans.append((name, lo, hi))
    return spans


def shade_zones(ax, run):
    for name, lo, hi in zone_spans(run):
        ax.axhspan(lo, hi, color=ZONE_COLOURS.get(name, "#eeeeee"), alpha=0.6, lw=0, zorder=0)
        ax.text(0.98, 0.5 * (lo + hi), name.replace("_", " "), transform=ax.get_yaxis_transform(),
                ha="right", va="center", fontsize=8, color="0.3")


def save(fig, out, name):
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, "%s.%s" % (name, ext)), dpi=150)
    plt.close(fig)
    print("plot: wrote %s.{png,svg}" % os.path.join(out, name))


def speed_scale(runs):
    """1, or each run's wall speed when the runs' wall speeds differ: their v_x is then drawn
    as v_x/V (the paper's rescaling, under which shear-cell profiles of one M~ and mu_pw
    collapse; §3.1)."""
    speeds = {r.measure.get("wall_velocity") for r in runs}
    if len(speeds) < 2 or not all(isinstance(v, (int, float)) and v > 0 for v in speeds):
        return None
    return [float(r.measure["wall_velocity"]) for r in runs]


def fit_lines_vx(ax, run, semilog, scale=1.0):
    """The flow-zone line and the exponentials of summary.json, v_x (over `scale`) against z."""
    zones = run.summary.get("zones", {})
    b = zones.get("B", {}).get("fit")
    lo, hi = value(zones.get("B", {}).get("bottom")), value(zones.get("B", {}).get("top"))
    if b and finite(lo, hi):
        zz = np.linspace(lo + (0.05 * (hi - lo) if semilog else 0.0), hi, 50)
        ax.plot((b["intercept"] + b["slope"] * zz) / scale, zz, "k--", lw=1, label="linear fit (B)")
    for name in ("D", "E", "F"):
        fit = (zones.get(name) or {}).get("fit")
        if not fit:
            continue
        lo, hi = value(zones[name]["bottom"]), value(zones[name]["top"])
        if not finite(lo, hi):
            continue
        zz = np.linspace(lo, hi, 50)
        ell, amp = value(fit["length"]), value(fit["amplitude"])
        ax.plot(amp * np.exp(zz / ell) / scale, zz, ":", color="k", lw=1.2,
                label=r"exp. fit (%s), $\ell=%.3g\pm%.2g$" % (name, abs(ell), fit["length"]["err"]))


def plot_vx(runs, out, semilog):
    fig, ax = plt.subplots(figsize=(5, 5))
    shade_zones(ax, runs[0])
    scales = speed_scale(runs)
    for r, v in zip(runs, scales or [1.0] * len(runs)):
        if r.z is None:
            continue
        ok = r.z["vx"] > 0 if semilog else np.ones(len(r.z), bool)
        ax.errorbar(r.z["vx"][ok] / v, r.z["z"][ok], xerr=r.z["vx_err"][ok] / v, fmt="o", ms=3, label=r.label)
    fit_lines_vx(ax, runs[0], semilog, scales[0] if scales else 1.0)
    if semilog:
        ax.set_xscale("log")
    ax.set_xlabel(r"$v_x/V$" if scales else V_LABEL)
    ax.set_ylabel(Z_LABEL)
    ax.legend(fontsize=7)
    save(fig, out, "vx_z_semilog" if semilog else "vx_z")


def plot_profile(runs, out, col, xlabel, name, logx=False):
    fig, ax = plt.subplots(figsize=(5, 5))
    shade_zones(ax, runs[0])
    for r in runs:
        if r.z is None:
            continue
        ax.errorbar(r.z[col], r.z["z"], xerr=r.z[col + "_err"], fmt="o", ms=3, label=r.label)
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(Z_LABEL)
    ax.legend(fontsize=7)
    save(fig, out, name)


def depths(z_values, count=5):
    """A few depths spread over the profile (bin centres present in the table)."""
    zs = np.unique(z_values)
    idx = np.unique(np.linspace(0, len(zs) - 1, count).round().astype(int))
    return zs[idx]


def plot_transverse(runs, out, col, ylabel, name):
    with_yz = [r for r in runs if r.yz is not None]
    if not with_yz:
        return
    fig, axes = plt.subplots(1, len(with_yz), figsize=(5 * len(with_yz), 4), squeeze=False)
    for ax, r in zip(axes[0], with_yz):
        for zc in depths(r.yz["z"]):
            rows = r.yz[r.yz["z"] == zc]
            ax.errorbar(rows["y"], rows[col], yerr=rows[col + "_err"], fmt="o-", ms=3,
                        label=r"$z/\langle d\rangle=%g$" % zc)
        ax.axhline(1.0, color="0.5", lw=0.8)
        ax.set_xlabel(r"$y/\langle d\rangle$")
        ax.set_ylabel(ylabel)
        ax.set_title(r.label, fontsize=9)
        ax.legend(fontsize=7)
    save(fig, out, name)


def significant(table, col):
    """Bins whose |value| exceeds twice its error: the ones the analysis's log fits keep."""
    return np.abs(table[col]) > 2.0 * table[col + "_err"]


def plot_t_gamma(runs, out):
    fig, ax = plt.subplots(figsize=(5, 4.5))
    drawn = 0
    for r in runs:
        if r.z is None:
            continue
        g, t = np.abs(r.z["gamma_dot"]), r.z["T"]
        ok = significant(r.z, "gamma_dot") & significant(r.z, "T")
        drawn += int(np.count_nonzero(ok & (g > 0) & (t > 0)))
        ax.errorbar(g[ok], t[ok], xerr=r.z["gamma_dot_err"][ok], yerr=r.z["T_err"][ok], fmt="o", ms=3, label=r.label)
    if drawn == 0:  # nothing a log-log plot can show (a static pile, T = 0): an empty figure says so
        ax.text(0.5, 0.5, r"no bin with $|\dot\gamma|$ and $T$ above $2\sigma$", ha="center", transform=ax.transAxes)
        save(fig, out, "T_vs_gamma")
        return
    for name, fit in runs[0].summary.get("kappa", {}).items():
        if not isinstance(fit, dict) or fit.get("kappa") is None or runs[0].z is None:
            continue
        lo, hi = fit["z_range"]
        if not finite(lo, hi):
            continue
        sel = (runs[0].z["z"] >= lo) & (runs[0].z["z"] <= hi) & significant(runs[0].z, "gamma_dot")
        if not np.any(sel):
            continue
        gg = np.geomspace(np.abs(runs[0].z["gamma_dot"][sel]).min(), np.abs(runs[0].z["gamma_dot"][sel]).max(), 20)
        k = fit["kappa"]
        ax.plot(gg, value(fit["prefactor"]) * gg ** value(k), "--",
                label=r"%s: $\kappa=%.3g\pm%.2g$" % (name.replace("_", " "), value(k), k["err"]))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(GAMMA_LABEL)
    ax.set_ylabel(T_LABEL)
    ax.legend(fontsize=7)
    save(fig, out, "T_vs_gamma")


def plot_kappa(runs, out):
    with_k = [r for r in runs if r.kappa is not None]
    if not with_k:
        return
    fig, ax = plt.subplots(figsize=(5, 5))
    shade_zones(ax, with_k[0])
    for r in with_k:
        ax.errorbar(r.kappa["kappa"], r.kappa["z"], xerr=r.kappa["kappa_err"], fmt="o", ms=3, label=r.label)
    for ref in (1.0, 2.0):
        ax.axvline(ref, color="0.5", lw=0.8, ls=":")
    ax.set_xlim(-1, 4)
    ax.set_xlabel(r"$\kappa = \mathrm{d}\ln T/\mathrm{d}\ln\dot\gamma$")
    ax.set_ylabel(Z_LABEL)
    ax.legend(fontsize=7)
    save(fig, out, "kappa_z")


def plot_friction(runs, out):
    with_w = [r for r in runs if r.wall is not None]
    if not with_w:
        return
    fig, axes = plt.subplots(1, 2, figsize=(9, 5), sharey=True)
    for ax, col, label in ((axes[0], "mu_tau", r"$\mu_\tau$"), (axes[1], "mu_tau_x", r"$\mu_{\tau,x}$")):
        shade_zones(ax, with_w[0])
        for r in with_w:
            line = ax.errorbar(r.wall[col], r.wall["z"], xerr=r.wall[col + "_err"], fmt="o", ms=3, label=r.label)
            if "mu_pw" in r.measure:
                ax.axvline(r.measure["mu_pw"], color=line[0].get_color(), ls="--", lw=1)
        ax.set_xlabel(label)
        ax.legend(fontsize=7, title=r"dashed: $\mu_{pw}$", title_fontsize=7)
    axes[0].set_ylabel(Z_LABEL)
    save(fig, out, "mu_tau_z")


def plot_psi(runs, out):
    with_p = [r for r in runs if r.psi is not None]
    if not with_p:
        return
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    for r in with_p:
        ok = r.psi["slip"] > 0
        dagger = r.summary.get("wall", {}).get("mu_dagger") or {}
        determined = finite(dagger.get("value"), dagger.get("err"))
        extra = r"; $\mu^\dagger_{\tau,x}=%.3g\pm%.2g$" % (dagger["value"], dagger["err"]) if determined else ""
        ax.errorbar(r.psi["slip"][ok], r.psi["psi"][ok], xerr=r.psi["slip_err"][ok], yerr=r.psi["psi_err"][ok],
                    fmt="o", ms=3, label=r.label + extra)
    ax.set_xscale("log")
    ax.set_xlabel(SLIP_LABEL)
    ax.set_ylabel(r"$\Psi=(\mu_{\tau,x}-\mu^\dagger_{\tau,x})/(\mu_{pw}-\mu^\dagger_{\tau,x})$")
    ax.legend(fontsize=7)
    save(fig, out, "psi_vs_slip")


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dirs", nargs="+")
    p.add_argument("-o", "--out", default=None)
    a = p.parse_args(argv)
    runs = [Run(d) for d in a.dirs]
    tell_apart(runs)
    if all(r.z is None for r in runs):
        print("plot: no profiles/profile_z.csv in %s" % ", ".join(a.dirs), file=sys.stderr)
        return 2
    out = a.out or os.path.join(a.dirs[0], "figures")
    os.makedirs(out, exist_ok=True)
    plot_vx(runs, out, semilog=False)
    plot_vx(runs, out, semilog=True)
    plot_profile(runs, out, "phi", r"$\phi$", "phi_z")
    plot_profile(runs, out, "T", T_LABEL, "T_z", logx=True)
    plot_transverse(runs, out, "vx_over_mean", r"$v_x(y,z)/\langle v_x(z)\rangle$", "vx_transverse")
    plot_transverse(runs, out, "T_over_mean", r"$T(y,z)/\langle T(z)\rangle$", "T_transverse")
    plot_t_gamma(runs, out)
    plot_kappa(runs, out)
    plot_friction(runs, out)
    plot_psi(runs, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
