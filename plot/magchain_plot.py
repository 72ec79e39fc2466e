#!/usr/bin/python3
"""magchain plot: PNG figures of runs, sweeps and verification tables (Debian matplotlib).

  ./magchain plot lissajous RUN_DIR... [--output FILE.png]
        stress vs strain and vs strain rate over the last analysed period (paper Figs 6, 8, 9, 19)
  ./magchain plot history RUN_DIR... [--output FILE.png]
        gamma/gamma0, sigma/max|sigma| and P1's deflection over time (Fig. 14)
  ./magchain plot chain RUN_DIR... [--output FILE.png] [--length L] [--height H] [--radius a]
        cylinder positions at gamma = 0 and gamma = gamma0 in the last period (Figs 16, 23)
  ./magchain plot modulus SWEEP.csv [--x mason|omega|N] [--group re_p|N|H0] [--where COL=VALUE]
        |G*|/(eta0 w) and Psi against x, one curve per group (Figs 10, 18, 20)
  ./magchain plot moduli SWEEP.csv [--x mason|omega] [--group re_p|H0] [--output FILE.png]
        G'/(eta0 w) and eta'/eta0 against x (Figs 12, 22)
  ./magchain plot phases SWEEP.csv [--group re_p] [--output FILE.png]
        Psi^{x-gamma} and Psi^{sigma-x} of P1 against 1/Mn (Fig. 15)
  ./magchain plot forces [verification/results/sph-vs-fe.csv] [--output FILE.png]
        relative error of the SPH magnetic force against FE, vs a/dp and vs wall time
  ./magchain plot error-chi [verification/results/sph-vs-fe.csv] [--output FILE.png]
        relative SPH force error against the FE of the same domain vs chi, one line per
        a/dp, one panel per configuration (box panels: the box truncation, dashed)
  ./magchain plot speed-error [SPH.csv [FE.csv]] [--output FILE.png]
        error against wall time of one solve, SPH at each a/dp and FE at each level, per
        configuration and chi (defaults: verification/results/sph-vs-fe.csv, sph-vs-fe-fe.csv)
  ./magchain plot geometry CASE.prm... [--output FILE.png]
        the scene's channel, walls, cylinders and field, read from the .prm, one panel each
  ./magchain plot table1 [verification/results/table1.csv] [--output FILE.png]
        sigma* against a/dp per variant, one panel per Mn, Kang et al.'s value and +-1 %
  ./magchain plot newtonian [verification/results/newtonian.csv] [--output FILE.png]
        |G*| and Psi errors against Appendix A vs H/dp, one line per Re and viscous step
  ./magchain plot time-to-solution [verification/results/time-to-solution.csv] [-o FILE.png]
        wall seconds per unit strain against a/dp per time integration (quick rows), and
        |sigma* error| against them (rows run to the steady state)
  ./magchain plot free-chain [verification/results/stokes-free-chain.csv] [-o FILE.png]
        the steady free chain in Stokes flow against Mn: sigma* with Kang et al. and the
        SPH Table 1 rows; the end joint's pull over hold, the chain's and end pair's tilt
  ./magchain plot fields FIELDS_DIR [--output FILE.png]
        FE field lines over |H|/H0 and the SPH-FE difference |dH|/H0, from the
        fields_grid.csv that `magchain fields` writes
  ./magchain plot sweep-forces SWEEP.csv --x COLUMN [--group COLUMN] [--where COL=VALUE]
        a `command = forces` sweep: max_i |F_sph - F_fe| / max |F_fe| of each case against
        the x column and against its CPU time, one curve per group value

SWEEP.csv is the table `magchain sweep` gathers (OUTPUT/sweep.csv) or
verification/results/saos.csv. Rows with mason = inf (no field) are drawn at the right
edge of Mn axes as open markers; rows with N = 0 (pure fluid) as a dotted Newtonian line.
"""
import argparse
import csv
import math
import os
import sys

import numpy as np


class _Pyplot:
    """matplotlib.pyplot (Agg backend), imported at first use: bad input fails fast."""

    def __getattr__(self, name):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as pyplot

        return getattr(pyplot, name)


plt = _Pyplot()


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_summary(run_dir):
    import json

    path = os.path.join(run_dir, "summary.json")
    if not os.path.exists(path):
        sys.exit(f"magchain plot: error: {path} does not exist (run the case first)")
    with open(path) as f:
        return json.load(f)


def columns(path, names):
    rows = read_csv(path)
    return {n: np.array([number(r[n]) for r in rows]) for n in names}


def label_of(run_dir, summary):
    d = summary.get("dimensionless", {})
    mn = d.get("Mn")
    mn = "inf" if mn in ("inf", None) else f"{float(mn):.3g}"
    return f"{os.path.basename(os.path.normpath(run_dir))} (Mn = {mn}, Re_p = {d.get('Re_p', 0):.3g})"


def last_period(summary, t):
    window = summary.get("analysis_window")
    if window:
        return (t >= window[0] - 1e-12) & (t <= window[1] + 1e-12)
    return np.ones_like(t, dtype=bool)


def save(fig, output, rect=None):
    fig.tight_layout(rect=rect)
    fig.savefig(output, dpi=130)
    plt.close(fig)
    print(f"wrote {output}")


def plot_lissajous(args):
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    for run in args.inputs:
        s = read_summary(run)
        c = columns(os.path.join(run, "stress.csv"),
                    ["t", "strain", "strain_rate", "sigma_bottom", "sigma_top"])
        keep = last_period(s, c["t"])
        sigma = 0.5 * (c["sigma_bottom"] + c["sigma_top"])
        lab = label_of(run, s)
        ax1.plot(c["strain"][keep], sigma[keep], label=lab)
        ax2.plot(c["strain_rate"][keep], sigma[keep], label=lab)
    ax1.set_xlabel(r"strain $\gamma$ [-]")
    ax1.set_ylabel(r"wall shear stress $\sigma_{xy}$ [Pa]")
    ax1.set_title("elastic Lissajous-Bowditch")
    ax2.set_xlabel(r"strain rate $\dot\gamma$ [1/s]")
    ax2.set_ylabel(r"wall shear stress $\sigma_{xy}$ [Pa]")
    ax2.set_title("viscous Lissajous-Bowditch")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.axhline(0, color="k", lw=0.5)
        ax.axvline(0, color="k", lw=0.5)
    ax1.legend(fontsize=7)
    save(fig, args.output or "lissajous.png")


def plot_history(args):
    fig, axes = plt.subplots(len(args.inputs), 1, figsize=(8, 3.2 * len(args.inputs)),
                             squeeze=False)
    for ax, run in zip(axes[:, 0], args.inputs):
        s = read_summary(run)
        c = columns(os.path.join(run, "stress.csv"),
                    ["t", "strain", "sigma_bottom", "sigma_top"])
        sigma = 0.5 * (c["sigma_bottom"] + c["sigma_top"])
        gamma0 = s["dimensionless"]["gamma0"]
        # Normalised by the largest value in the analysed period (the start-up transient
        # may exceed it).
        window = last_period(s, c["t"])
        ax.plot(c["t"], c["strain"] / gamma0, label=r"$\gamma/\gamma_0$")
        ax.plot(c["t"], sigma / np.nanmax(np.abs(sigma[window])),
                label=r"$\sigma_{xy}/\max|\sigma_{xy}|$ (analysed period)")
        chain_csv = os.path.join(run, "chain.csv")
        if os.path.exists(chain_csv):
            ch = columns(chain_csv, ["t", "P1_dx"])
            # P1 is the bottom cylinder: its affine displacement is -gamma (H/2 - y1).
            d = -ch["P1_dx"]
            ax.plot(ch["t"], d / np.nanmax(np.abs(d[last_period(s, ch["t"])])),
                    label=r"$-\Delta x_{P1}/\max|\Delta x_{P1}|$ (P1 position)")
        ax.set_xlabel("time t [s]")
        ax.set_ylabel("normalised [-]")
        ax.set_ylim(-1.5, 1.5)
        ax.set_title(label_of(run, s), fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    save(fig, args.output or "history.png")


def plot_chain(args):
    from matplotlib.patches import Ellipse

    fig, axes = plt.subplots(1, 2, figsize=(8, 6), sharey=True)
    half = 0.5 * args.length
    for k, run in enumerate(args.inputs):
        s = read_summary(run)
        rows = read_csv(os.path.join(run, "cylinders.csv"))
        stress = columns(os.path.join(run, "stress.csv"), ["t", "strain"])
        keep = last_period(s, stress["t"])
        t_win, g_win = stress["t"][keep], stress["strain"][keep]
        gamma0 = s["dimensionless"]["gamma0"]
        # gamma = 0 while rising, and gamma = gamma0, in the analysed period.
        rising = np.where((g_win[:-1] <= 0) & (g_win[1:] > 0))[0]
        t_zero = t_win[rising[0] + 1] if len(rising) else t_win[0]
        t_peak = t_win[np.argmax(g_win)]
        times = np.array(sorted({number(r["t"]) for r in rows}))
        shade = 0.25 + 0.6 * k / max(1, len(args.inputs) - 1) if len(args.inputs) > 1 else 0.6
        for ax, target, title in ((axes[0], t_zero, r"$\gamma = 0$"),
                                  (axes[1], t_peak, r"$\gamma = \gamma_0$")):
            t_near = times[np.argmin(np.abs(times - target))]
            for r in rows:
                if number(r["t"]) != t_near:
                    continue
                x = (number(r["x"]) % args.length - half) / half
                y = number(r["y"]) / args.height
                # x^ and y/H scale differently: a circle of radius a is an ellipse here.
                ax.add_patch(Ellipse((x, y), 2 * args.radius / half, 2 * args.radius / args.height,
                                     color=str(1 - shade), alpha=0.8, ec="k", lw=0.4,
                                     label=label_of(run, s) if r["cylinder"] == "1" else None))
            ax.set_title(f"{title} (t = {t_near:.3f} s, gamma0 = {gamma0:.3g})")
    for ax in axes:
        ax.set_xlim(-1, 1)
        ax.set_ylim(0, 1)
        ax.set_aspect(args.height / half)
        ax.set_xlabel(r"$\hat x = (x - L/2)/(L/2)$ [-]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("y / H [-]")
    axes[1].legend(fontsize=6, loc="lower right")
    save(fig, args.output or "chain.png")


def group_rows(rows, group):
    groups = {}
    for r in rows:
        if r.get("status", "completed") != "completed":
            continue
        groups.setdefault(r.get(group, ""), []).append(r)
    return groups


def draw_vs(ax, rows, x, y, group, scale=1.0):
    """One curve per group value; Mn = inf at the right edge (open marker)."""
    groups = group_rows(rows, group)
    finite_x = [number(r[x]) for r in rows if math.isfinite(number(r[x])) and number(r["N"]) > 0]
    right = max(finite_x) * 1.6 if finite_x else 1.0
    for i, (g, members) in enumerate(sorted(groups.items(), key=lambda kv: number(kv[0]))):
        colour = f"C{i % 10}"
        fluid = [r for r in members if number(r["N"]) == 0]
        pts = sorted((number(r[x]), number(r[y]) * scale) for r in members
                     if number(r["N"]) > 0 and math.isfinite(number(r[x])))
        name = f"{group} = {g}"
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=colour, label=name)
        for r in members:
            if number(r["N"]) > 0 and math.isinf(number(r[x])):
                ax.plot([right], [number(r[y]) * scale], "o", mfc="none", color=colour,
                        label=f"{name}, no field (H0 = 0)")
                ax.axhline(number(r[y]) * scale, color=colour, ls="--", lw=0.7)
        for r in fluid:
            ax.axhline(number(r[y]) * scale, color=colour, ls=":", lw=1.0,
                       label=f"{name}, Newtonian fluid (no particles)")
    if x == "mason":
        ax.set_xscale("log")
        ax.annotate(r"$Mn\to\infty$", (right, 0), xycoords=("data", "axes fraction"),
                    ha="center", va="bottom", fontsize=7)
    ax.grid(alpha=0.3, which="both")


AXIS = {"mason": "Mason number Mn [-]", "omega": r"angular frequency $\omega$ [rad/s]",
        "N": "cylinders per chain N [-]", "re_p": r"particle Reynolds number $Re_p$ [-]"}


def table_rows(args):
    """Rows of the table, kept where every --where COLUMN=VALUE holds (numbers compared to
    4 significant digits, 'inf' as infinity, otherwise as text). Rows without cylinders
    (N = 0, the Newtonian baseline) are never dropped by a condition on N."""
    rows = read_csv(args.inputs[0])
    for condition in args.where:
        column, _, wanted = condition.partition("=")
        if rows and column not in rows[0]:
            sys.exit(f"magchain plot: error: --where: {args.inputs[0]} has no column '{column}'")

        def keep(r, column=column, wanted=wanted):
            a, b = number(r[column]), number(wanted)
            if math.isnan(b):
                return r[column] == wanted
            return a == b or (math.isfinite(a) and abs(a - b) <= 5e-4 * max(abs(a), abs(b)))

        rows = [r for r in rows if keep(r) or (column == "N" and number(r.get("N")) == 0)]
    return rows


def plot_modulus(args):
    rows = table_rows(args)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    draw_vs(ax1, rows, args.x, "G_abs_norm", args.group)
    draw_vs(ax2, rows, args.x, "psi_deg", args.group)
    ax1.set_ylabel(r"$|G^*|/(\eta_0\omega)$ [-]")
    ax2.set_ylabel(r"phase angle $\Psi$ [deg]")
    ax2.axhline(90, color="k", lw=0.6)
    for ax in (ax1, ax2):
        ax.set_xlabel(AXIS.get(args.x, args.x))
    ax1.legend(fontsize=6)
    save(fig, args.output or "modulus.png")


def plot_moduli(args):
    rows = table_rows(args)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    draw_vs(ax1, rows, args.x, "G_storage_norm", args.group)
    draw_vs(ax2, rows, args.x, "eta_dynamic_norm", args.group)
    ax1.set_ylabel(r"apparent storage modulus $G'/(\eta_0\omega)$ [-]")
    ax2.set_ylabel(r"dynamic viscosity $\eta'/\eta_0$ [-]")
    ax1.axhline(0, color="k", lw=0.6)
    for ax in (ax1, ax2):
        ax.set_xlabel(AXIS.get(args.x, args.x))
    ax1.legend(fontsize=6)
    save(fig, args.output or "moduli.png")


def plot_phases(args):
    rows = [r for r in table_rows(args) if number(r.get("N", 1)) > 0]
    for r in rows:
        mn = number(r["mason"])
        r["inverse_mason"] = 0.0 if math.isinf(mn) else 1.0 / mn
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    draw_vs(ax1, rows, "inverse_mason", "psi_x_gamma_deg", args.group)
    draw_vs(ax2, rows, "inverse_mason", "psi_sigma_x_deg", args.group)
    ax1.set_ylabel(r"$\Psi^{x-\gamma}$ of P1 [deg] (> 0: chain leads)")
    ax2.set_ylabel(r"$\Psi^{\sigma_{xy}-x}$ of P1 [deg]")
    for ax in (ax1, ax2):
        ax.set_xlabel(r"$Mn^{-1}$ [-] (0: no field)")
        ax.axhline(0, color="k", lw=0.6)
    ax1.legend(fontsize=6)
    save(fig, args.output or "phases.png")


def plot_forces(args):
    path = args.inputs[0] if args.inputs else "verification/results/sph-vs-fe.csv"
    rows = read_csv(path)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    series = {}
    for r in rows:
        if r.get("quick", "0") == "1" and args.full_only:
            continue
        key = (r["configuration"], r["chi"], r["quantity"], r.get("formulation", "paper"))
        series.setdefault(key, []).append((number(r["a_over_dp"]),
                                           abs(number(r["relative_error"])),
                                           number(r["wall_time_s"])))
    for i, (key, pts) in enumerate(sorted(series.items())):
        pts = sorted(set(pts))
        lab = f"{key[0]}, chi = {key[1]}: {key[2]} ({key[3]})"
        style = ["o-", "s--", "^-."][i % 3]
        ax1.loglog([p[0] for p in pts], [p[1] for p in pts], style, color=f"C{i % 10}",
                   label=lab)
        ax2.loglog([p[2] for p in pts], [p[1] for p in pts], style, color=f"C{i % 10}")
    ax1.set_xlabel(r"resolution $a/d_p$ [-]")
    ax2.set_xlabel("SPH magnetic solve wall time [s]")
    for ax in (ax1, ax2):
        ax.set_ylabel("|relative error| of the SPH force vs FE [-]")
        ax.grid(alpha=0.3, which="both")
    ax1.legend(fontsize=6)
    save(fig, args.output or "sph-vs-fe.png")


def fail(message):
    """Bad input: one line on stderr, exit code 2."""
    print(f"magchain plot: error: {message}", file=sys.stderr)
    sys.exit(2)


def read_table(path, needed, producer="./magchain verify sph-vs-fe"):
    """The rows of a CSV table that has the needed columns; otherwise one line, exit 2."""
    if not os.path.exists(path):
        fail(f"{path} does not exist (run {producer} first)")
    rows = read_csv(path)
    missing = [c for c in needed if rows and c not in rows[0]]
    if missing or not rows:
        fail(f"{path} has no column '{missing[0]}'" if missing else f"{path} has no rows")
    return rows


def variant_rows(rows):
    """The full-study rows (quick = 0) where the table has them, else the --quick rows."""
    full = [r for r in rows if r.get("quick", "0") == "0"]
    return full if full else rows


def panel_grid(count, width=4.2, height=3.4):
    cols = min(4, count)
    nrows = (count + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(width * cols, height * nrows), squeeze=False)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:count])


SPH_COLUMNS = ["configuration", "domain", "chi", "a_over_dp", "relative_error", "wall_time_s"]


def plot_error_chi(args):
    path = args.inputs[0] if args.inputs else "verification/results/sph-vs-fe.csv"
    rows = variant_rows(read_table(path, SPH_COLUMNS))
    panels = []
    for r in rows:
        if (r["configuration"], r["domain"]) not in panels:
            panels.append((r["configuration"], r["domain"]))
    fig, axes = panel_grid(len(panels))
    resolutions = sorted({number(r["a_over_dp"]) for r in rows})
    formulations = sorted({r.get("formulation", "paper") for r in rows}, reverse=True)
    for ax, (name, domain) in zip(axes, panels):
        members = [r for r in rows if (r["configuration"], r["domain"]) == (name, domain)]
        for i, res in enumerate(resolutions):
            for formulation in formulations:
                # paper: circles, solid; interface: squares, dashed
                style = "o-" if formulation == "paper" else "s--"
                mine = [r for r in members if number(r["a_over_dp"]) == res
                        and r.get("formulation", "paper") == formulation
                        and number(r["relative_error"]) > 0]
                pts = sorted((number(r["chi"]), number(r["relative_error"])) for r in mine)
                if pts:
                    label = f"a/dp = {res:g}" + (f" ({formulation})" if len(formulations) > 1
                                                 else "")
                    ax.loglog([p[0] for p in pts], [p[1] for p in pts], style,
                              color=f"C{i % 10}", ms=4, label=label)
                # open markers: forces on r = a from the interior field (no fluid ring, M5)
                surface = [(number(r["chi"]), number(r["relative_error"])) for r in mine
                           if "surface" in r.get("force_method", "")]
                if surface:
                    ax.loglog([p[0] for p in surface], [p[1] for p in surface], style[0],
                              ms=4, mfc="white", color=f"C{i % 10}")
        # the box truncation: fine FE of the box against the free-space multipole
        trunc = sorted({(number(r["chi"]), number(r.get("fe_error_vs_multipole")))
                        for r in members if number(r.get("fe_error_vs_multipole")) > 0})
        if trunc:
            ax.loglog([p[0] for p in trunc], [p[1] for p in trunc], "k--", lw=1,
                      label="FE box vs multipole (truncation)")
        failed = [r for r in members if r.get("computed", "").startswith("SPH failed")]
        if failed:
            ax.text(0.02, 0.02, f"{len(failed)} SPH solves failed", transform=ax.transAxes,
                    fontsize=7, color="r")
        ax.set_title(f"{name} ({domain})", fontsize=9)
        ax.set_xlabel(r"susceptibility $\chi$ [-]" + "  (open: forces from the interior field)"
                      if any("surface" in r.get("force_method", "") for r in members)
                      else r"susceptibility $\chi$ [-]", fontsize=8)
        ax.set_ylabel(r"$\max_i|F_i - F_i^{FE}| / \max_i|F_i^{FE}|$", fontsize=8)
        ax.grid(alpha=0.3, which="both")
    legend = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    ncol = min(len(legend), 6)
    fig.legend(list(legend.values()), list(legend.keys()), loc="upper center",
               ncol=ncol, fontsize=8)
    legend_rows = (len(legend) + ncol - 1) // ncol  # about 0.22 inch each
    top = 1 - (0.22 * legend_rows + 0.1) / fig.get_figheight()
    save(fig, args.output or "sph-vs-fe-error-chi.png", rect=(0, 0, 1, min(0.94, top)))


def plot_speed_error(args):
    sph_path = args.inputs[0] if args.inputs else "verification/results/sph-vs-fe.csv"
    fe_path = args.inputs[1] if len(args.inputs) > 1 else os.path.join(
        os.path.dirname(sph_path) or ".", "sph-vs-fe-fe.csv")
    sph = variant_rows(read_table(sph_path, SPH_COLUMNS))
    fe = [r for r in variant_rows(read_table(
        fe_path, ["test", "configuration", "domain", "chi", "degree", "mesh_size_over_a",
                  "relative_error", "wall_time_s"])) if r["test"] == "cost"]
    if not fe:
        fail(f"{fe_path} has no 'cost' rows")
    panels = []
    for r in fe:
        if (r["configuration"], r["domain"], r["chi"]) not in panels:
            panels.append((r["configuration"], r["domain"], r["chi"]))
    fig, axes = panel_grid(len(panels))
    for ax, (name, domain, chi) in zip(axes, panels):
        def same(r):
            return ((r["configuration"], r["domain"]) == (name, domain)
                    and number(r["chi"]) == number(chi))
        s = sorted((number(r["wall_time_s"]), number(r["relative_error"]), number(r["a_over_dp"]))
                   for r in sph if same(r) and number(r["relative_error"]) > 0
                   and r.get("formulation", "paper") == "paper")
        si = sorted((number(r["wall_time_s"]), number(r["relative_error"]), number(r["a_over_dp"]))
                    for r in sph if same(r) and number(r["relative_error"]) > 0
                    and r.get("formulation", "paper") == "interface")
        if si:
            ax.loglog([p[0] for p in si], [p[1] for p in si], "*", ms=7, color="C6",
                      label="SPH interface formulation")
            for p in si:
                ax.annotate(f"{p[2]:g}", (p[0], p[1]), fontsize=6, color="C6",
                            xytext=(3, 2), textcoords="offset points")
        f = sorted((number(r["wall_time_s"]), number(r["relative_error"]), r["degree"],
                    number(r["mesh_size_over_a"])) for r in fe
                   if same(r) and number(r["relative_error"]) > 0)
        if s:
            ax.loglog([p[0] for p in s], [p[1] for p in s], "o", color="C0",
                      label="SPH paper formulation")
            surface = [(number(r["wall_time_s"]), number(r["relative_error"])) for r in sph
                       if same(r) and number(r["relative_error"]) > 0
                       and "surface" in r.get("force_method", "")
                       and r.get("formulation", "paper") == "paper"]
            if surface:  # open: forces from the interior field (M5), no fluid ring fits
                ax.loglog([p[0] for p in surface], [p[1] for p in surface], "o", mfc="white",
                          color="C0", label="SPH, forces from the interior field")
            for p in s:
                ax.annotate(f"{p[2]:g}", (p[0], p[1]), fontsize=6, color="C0",
                            xytext=(3, 2), textcoords="offset points")
        for k, degree in enumerate(sorted({p[2] for p in f})):
            pts = sorted((p for p in f if p[2] == degree), key=lambda p: -p[3])
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], ["s-", "^-", "D-"][k % 3],
                      color=f"C{k + 1}", ms=4, label=f"FE Q{degree}")
            for p in pts:
                ax.annotate(f"a/{1 / p[3]:g}", (p[0], p[1]), fontsize=6, color=f"C{k + 1}",
                            xytext=(3, -8), textcoords="offset points")
        ax.set_title(f"{name} ({domain}), chi = {chi}", fontsize=9)
        ax.set_xlabel("wall time of one solve [s]")
        ax.set_ylabel("relative force error vs fine FE [-]", fontsize=8)
        ax.grid(alpha=0.3, which="both")
    axes[0].legend(fontsize=6, title="SPH: a/dp; FE: mesh size", title_fontsize=6)
    save(fig, args.output or "sph-vs-fe-speed-error.png")


# Defaults of the scene parameters the geometry figure needs (src/input/scene.cpp).
SCENE_DEFAULTS = {"Domain/length": "0.01", "Domain/height": "0.025",
                  "Particles/radius": "0.00125", "Particles/centers": "",
                  "Particles/chain cylinders": "0", "Particles/chain gap": "1",
                  "Particles/chain center": "", "Particles/susceptibility": "1",
                  "SPH/particles per radius": "18.75", "SPH/particle spacing": "0",
                  "Flow/mode": "saos", "Magnetics/solver": "fe",
                  "Magnetics/Mason number": "", "Magnetics/applied field": "0"}
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "cm": 1e-2}


def read_prm(path):
    """The 'set' entries of a deal.II parameter file, as {"Section/name": text}."""
    if not os.path.exists(path):
        fail(f"{path} does not exist")
    values, sections = dict(SCENE_DEFAULTS), []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            words = line.split()
            if not words:
                continue
            if words[0] == "subsection":
                sections.append(line[len("subsection"):].strip())
            elif words[0] == "end":
                sections.pop()
            elif words[0] == "set" and "=" in line:
                name, _, value = line[3:].partition("=")
                values["/".join(sections + [name.strip()])] = value.strip()
    return values


def length_or_spacings(text, name):
    """(value in m, False) for '1.25 mm', (value, True) for a bare number of spacings."""
    words = text.split()
    try:
        value = float(words[0])
    except (IndexError, ValueError):
        fail(f"{name}: cannot read '{text}'")
    if len(words) == 1:
        return value, True
    if words[1] not in LENGTH_UNITS:
        fail(f"{name}: unit '{words[1]}' is not a length")
    return value * LENGTH_UNITS[words[1]], False


def length(values, name):
    value, bare = length_or_spacings(values[name], name)
    return value  # a bare number is in m


def scene_centers(values):
    """Cylinder centres as src/input/scene.cpp makes them: Particles/centers, or a vertical
    chain of 'chain cylinders' centred at 'chain center' with surface gaps 'chain gap'."""
    L, H, a = (length(values, k) for k in ("Domain/length", "Domain/height", "Particles/radius"))
    spacing = length(values, "SPH/particle spacing") or a / float(values["SPH/particles per radius"])
    text = values["Particles/centers"].strip().strip('"')
    if text:
        return [tuple(length_or_spacings(c, "Particles/centers")[0] for c in item.split(","))
                for item in text.split(";") if item.strip()], spacing
    n = int(float(values["Particles/chain cylinders"]))
    gap, in_spacings = length_or_spacings(values["Particles/chain gap"], "Particles/chain gap")
    gap = gap * spacing if in_spacings else gap
    center = values["Particles/chain center"].strip().strip('"')
    cx, cy = ([length_or_spacings(c, "Particles/chain center")[0] for c in center.split(",")]
              if center else (0.5 * L, 0.5 * H))
    pitch = 2 * a + gap
    return [(cx, cy + (k - 0.5 * (n - 1)) * pitch) for k in range(n)], spacing


def plot_geometry(args):
    from matplotlib.patches import Circle, FancyArrowPatch, Rectangle

    scenes = [(path, read_prm(path)) for path in args.inputs]
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.2 * len(scenes), 6.2), squeeze=False)
    for ax, (path, v) in zip(axes[0], scenes):
        L, H, a = (length(v, k) for k in ("Domain/length", "Domain/height", "Particles/radius"))
        centers, dp = scene_centers(v)
        mm = 1e3
        wall = 0.06 * H
        for y0 in (-wall, H):  # the walls, drawn as hatched bands
            ax.add_patch(Rectangle((0, y0 * mm), L * mm, wall * mm, fc="0.85", ec="k",
                                   hatch="///", lw=0.8))
        for x in (0, L):  # periodic sides
            ax.plot([x * mm, x * mm], [0, H * mm], "k--", lw=0.8)
        for k, (x, y) in enumerate(centers):
            for shift in (-L, 0, L):  # periodic images where a cylinder crosses a side
                if -a < x + shift < L + a:
                    ax.add_patch(Circle(((x + shift) * mm, y * mm), a * mm, fc="C1", ec="k",
                                        lw=0.6, alpha=0.9 if shift == 0 else 0.35))
        steady = v["Flow/mode"].strip() == "steady"
        for y, sign in ((H + 0.5 * wall, 1), (-0.5 * wall, -1)):
            ax.add_patch(FancyArrowPatch((0.5 * L * mm - sign * 0.2 * L * mm, y * mm),
                                         (0.5 * L * mm + sign * 0.2 * L * mm, y * mm),
                                         arrowstyle="-|>" if steady else "<|-|>",
                                         mutation_scale=12, color="C0", lw=1.5))
        wall_text = r"walls at $\pm U_0$" if steady else r"walls at $\pm U_0\cos\omega t$"
        ax.text(0.5 * L * mm, (H + 1.6 * wall) * mm, wall_text, ha="center", fontsize=8,
                color="C0")
        field = v["Magnetics/solver"].strip() != "none" and v["Magnetics/Mason number"] != "inf"
        if field:
            ax.add_patch(FancyArrowPatch((0.08 * L * mm, 0.12 * H * mm),
                                         (0.08 * L * mm, 0.30 * H * mm), arrowstyle="-|>",
                                         mutation_scale=14, color="C3", lw=2))
            ax.text(0.12 * L * mm, 0.2 * H * mm, r"$H_0$", color="C3", fontsize=11)
        chi = v["Particles/susceptibility"]
        mason = v["Magnetics/Mason number"] or "from the applied field"
        gaps = ""
        if len(centers) > 1:
            g = min(math.dist(p, q) for i, p in enumerate(centers) for q in centers[i + 1:]) - 2 * a
            gaps = f", smallest gap a/{a / g:.3g}" if g > 0 else ""
        ax.set_title(f"{os.path.basename(path)}\n{len(centers)} cylinders, a = {a * mm:g} mm, "
                     f"chi = {chi}{gaps}\nL = {L * mm:g} mm, H = {H * mm:g} mm, "
                     f"{'steady shear' if steady else 'SAOS'}, Mn = {mason}", fontsize=8)
        ax.set_xlim(-0.05 * L * mm, 1.05 * L * mm)
        ax.set_ylim(-1.2 * wall * mm, (H + 2.4 * wall) * mm)
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm] (periodic)")
        ax.set_ylabel("y [mm]")
    save(fig, args.output or "geometry.png")


TABLE1_COLUMNS = ["magnetics", "viscous_step", "contact_step", "mason", "a_over_dp",
                  "sigma_star", "reference", "steady_reached"]


def free_chain_sigma_star(mason, path="verification/results/stokes-free-chain.csv"):
    """sigma* of the steady Stokes chain at the scene's contact range (a/18.75), or None."""
    if not os.path.exists(path):
        return None
    for r in read_csv(path):
        if (r.get("quick") == "0" and r.get("converged") == "yes"
                and abs(number(r["contact_range_over_a"]) - 1 / 18.75) < 1e-3
                and abs(number(r["mason"]) - mason) < 1e-9):
            return number(r["sigma_star"])
    return None


def plot_table1(args):
    path = args.inputs[0] if args.inputs else "verification/results/table1.csv"
    rows = read_table(path, TABLE1_COLUMNS, "./magchain verify table1 --quick")
    masons = sorted({number(r["mason"]) for r in rows}, reverse=True)
    solvers = [m for m in ("fe", "sph") if any(r["magnetics"] == m for r in rows)]
    fig, axes = plt.subplots(len(solvers), len(masons), figsize=(6.2 * len(masons),
                             3.6 * len(solvers) + 0.9), squeeze=False)
    variants = sorted({(r["magnetics"], r["viscous_step"], r["contact_step"]) for r in rows})
    colours = {v: f"C{i % 10}" for i, v in enumerate(sorted({v[1:] for v in variants}))}
    for row, solver in zip(axes, solvers):
        for ax, mason in zip(row, masons):
            members = [r for r in rows if number(r["mason"]) == mason and r["magnetics"] == solver
                       and math.isfinite(number(r["sigma_star"]))]
            ref = next(number(r["reference"]) for r in rows if number(r["mason"]) == mason)
            ax.axhspan(0.99 * ref, 1.01 * ref, color="0.85", label=r"Kang et al. $\pm$1 %")
            ax.axhline(ref, color="k", lw=1, label="Kang et al. (2.704, 3.921)")
            stokes = free_chain_sigma_star(mason)
            if stokes is not None:
                ax.axhline(stokes, color="0.3", lw=1, ls="--",
                           label="steady chain in Stokes flow (verify stokes-free-chain)")
            for variant in variants:
                if variant[0] != solver:
                    continue
                pts = sorted((number(r["a_over_dp"]), number(r["sigma_star"]),
                              r["steady_reached"] == "1") for r in members
                             if (r["magnetics"], r["viscous_step"], r["contact_step"]) == variant)
                if not pts:
                    continue
                name = variant[1] + (", implicit contact" if variant[2] == "implicit" else "")
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=colours[variant[1:]],
                        ms=5, label=name)
                for p in pts:
                    if not p[2]:
                        ax.plot(p[0], p[1], "x", color="k", ms=8, label="not steady")
            ax.set_xscale("log")
            ax.set_xticks([6, 9, 12.5, 18.75])
            ax.set_xticklabels(["6", "9", "12.5", "18.75"])
            ax.minorticks_off()
            ax.set_xlim(5.5, 20.5)
            ax.set_xlabel(r"resolution $a/d_p$ [-]")
            ax.set_ylabel(r"$\sigma^* = \sigma_{xy}/(\eta_0\dot\gamma_0)$ [-]")
            ax.set_title(f"{solver.upper()} magnetics, Mn = {mason:g} (Kang et al. {ref:g})",
                         fontsize=10)
            ax.grid(alpha=0.3)
    handles = {}
    for ax in axes.flat:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    fig.legend(list(handles.values()), list(handles.keys()), loc="lower center", ncol=4,
               fontsize=7)
    save(fig, args.output or "table1.png", rect=(0, 0.9 / (3.6 * len(solvers) + 0.9), 1, 1))


TIME_COLUMNS = ["variant", "a_over_dp", "wall_s_per_strain", "error_percent", "quick"]


def plot_time_to_solution(args):
    path = args.inputs[0] if args.inputs else "verification/results/time-to-solution.csv"
    rows = read_table(path, TIME_COLUMNS, "./magchain verify time-to-solution --quick")
    # the scene's Mason number (the rows at 0.14 and 0.016 compare two steps at a/dp = 18.75)
    rows = [r for r in rows if r.get("mason_number", "0.16") in ("0.16", "")]
    variants = list(dict.fromkeys(r["variant"] for r in rows))
    colours = {v: f"C{i % 10}" for i, v in enumerate(variants)}
    fig, (cost, error) = plt.subplots(1, 2, figsize=(11, 4.2))
    for variant in variants:
        for quick, style in (("1", "o-"), ("0", "s--")):
            pts = sorted((number(r["a_over_dp"]), number(r["wall_s_per_strain"])) for r in rows
                         if r["variant"] == variant and r["quick"] == quick)
            if pts:
                cost.plot([p[0] for p in pts], [p[1] for p in pts], style, color=colours[variant],
                          ms=5, label=variant + (" (to steady state)" if quick == "0" else ""))
        pts = [(number(r["wall_s_per_strain"]), abs(number(r["error_percent"])),
                number(r["a_over_dp"])) for r in rows
               if r["variant"] == variant and r["quick"] == "0" and r["error_percent"] != ""]
        for wall, err, resolution in pts:
            error.plot(wall, err, "o", color=colours[variant], ms=6)
            error.annotate(f"{resolution:g}", (wall, err), textcoords="offset points",
                           xytext=(4, 3), fontsize=7)
        if pts:
            error.plot([], [], "o", color=colours[variant], label=variant)
    cost.set_xscale("log")
    cost.set_yscale("log")
    cost.set_xticks([6, 9, 12.5, 18.75])
    cost.set_xticklabels(["6", "9", "12.5", "18.75"])
    cost.minorticks_off()
    cost.set_xlabel(r"resolution $a/d_p$ [-]")
    cost.set_ylabel("wall seconds per unit strain (2 cores)")
    cost.set_title("Cost (quick: gdot t = 0.1 from the start)", fontsize=10)
    cost.grid(alpha=0.3)
    cost.legend(fontsize=7)
    error.axhline(1.0, color="0.5", lw=1, ls=":", label="1 %")
    error.set_xscale("log")
    error.set_ylim(bottom=0)
    error.set_xlabel("wall seconds per unit strain (2 cores)")
    error.set_ylabel(r"$|\sigma^*/2.704 - 1|$ [%]")
    error.set_title("Error against cost, to the steady state (labels: a/dp)", fontsize=10)
    error.grid(alpha=0.3)
    error.legend(fontsize=7)
    save(fig, args.output or "time-to-solution.png")


FREE_CHAIN_COLUMNS = ["contact_range_over_a", "mason", "converged", "sigma_star",
                      "pull_over_hold", "tilt_deg", "end_pair_deg", "quick"]


def plot_free_chain(args):
    path = args.inputs[0] if args.inputs else "verification/results/stokes-free-chain.csv"
    rows = read_table(path, FREE_CHAIN_COLUMNS, "./magchain verify stokes-free-chain")
    quick = "0" if any(r["quick"] == "0" for r in rows) else "1"
    rows = sorted((r for r in rows if r["quick"] == quick), key=lambda r: number(r["mason"]))
    ranges = list(dict.fromkeys(r["contact_range_over_a"] for r in rows))
    fig, (stress, joint) = plt.subplots(1, 2, figsize=(11, 4.2))
    angle = joint.twinx()
    for i, contact in enumerate(ranges):
        done = [r for r in rows if r["contact_range_over_a"] == contact and r["converged"] == "yes"]
        mn = [number(r["mason"]) for r in done]
        name = f"contact range {number(contact):.4g} a"
        stress.plot(mn, [number(r["sigma_star"]) for r in done], "o-", color=f"C{i}", ms=4,
                    label="steady chain in Stokes flow, " + name)
        joint.plot(mn, [number(r["pull_over_hold"]) for r in done], "o-", color=f"C{i}", ms=4,
                   label="pull / hold, " + name)
        if i == 0:
            angle.plot(mn, [number(r["tilt_deg"]) for r in done], "s--", color="0.4", ms=3,
                       label="chain tilt, " + name)
            angle.plot(mn, [number(r["end_pair_deg"]) for r in done], "^:", color="0.4", ms=3,
                       label="end pair's axis, " + name)
        failed = [number(r["mason"]) for r in rows
                  if r["contact_range_over_a"] == contact and r["converged"] != "yes"]
        if failed:
            stress.axvline(min(failed), color=f"C{i}", ls=":", lw=1)
    stress.plot([0.016, 0.16], [3.921, 2.704], "k*", ms=11, label="Kang et al. (2012)")
    table1 = "verification/results/table1.csv"
    if os.path.exists(table1):
        sph = [(number(r["mason"]), number(r["sigma_star"])) for r in read_csv(table1)
               if r.get("magnetics") == "fe" and r.get("steady_reached") == "1"]
        stress.plot([p[0] for p in sph], [p[1] for p in sph], "_", color="C3", ms=14, mew=1.5,
                    label="SPH runs of verify table1 (FE magnetics)")
    stress.plot([], [], ":", color="0.5", label="first Mn without a steady chain")
    stress.set_xscale("log")
    stress.set_xlabel("Mason number Mn [-]")
    stress.set_ylabel(r"$\sigma^* = \sigma_{xy}/(\eta_0\dot\gamma_0)$ [-]")
    stress.set_title("Wall stress of the steady chain", fontsize=10)
    stress.grid(alpha=0.3)
    stress.legend(fontsize=7)
    joint.axhline(1.0, color="0.5", lw=1, ls=":")
    joint.set_xscale("log")
    joint.set_ylim(0, 1.1)
    joint.set_xlabel("Mason number Mn [-]")
    joint.set_ylabel("end cylinder: Stokes pull / magnetic hold [-]")
    angle.set_ylabel("angle from the field [deg]")
    handles, labels = joint.get_legend_handles_labels()
    more, more_labels = angle.get_legend_handles_labels()
    joint.legend(handles + more, labels + more_labels, fontsize=7, loc="upper left")
    joint.set_title("The end joint", fontsize=10)
    joint.grid(alpha=0.3)
    save(fig, args.output or "stokes-free-chain.png")


def plot_newtonian(args):
    path = args.inputs[0] if args.inputs else "verification/results/newtonian.csv"
    needed = ["re", "H_over_dp", "viscous_step", "G_rel_error", "psi_error_deg"]
    rows = variant_rows(read_table(path, needed, "./magchain verify newtonian --quick"))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    steps = sorted({r["viscous_step"] for r in rows})
    styles = {s: st for s, st in zip(steps, ["o-", "s--", "^:", "D-."])}
    for i, re in enumerate(sorted({number(r["re"]) for r in rows})):
        for step in steps:
            pts = sorted((number(r["H_over_dp"]), abs(number(r["G_rel_error"])),
                          abs(number(r["psi_error_deg"]))) for r in rows
                         if number(r["re"]) == re and r["viscous_step"] == step)
            if not pts:
                continue
            lab = f"Re = {re:g}, {step}"
            ax1.loglog([p[0] for p in pts], [p[1] for p in pts], styles[step], color=f"C{i}",
                       ms=4, label=lab)
            ax2.loglog([p[0] for p in pts], [max(p[2], 1e-6) for p in pts], styles[step],
                       color=f"C{i}", ms=4, label=lab)
    ax1.set_ylabel(r"$|\,|G^*|/|G^*_{exact}| - 1\,|$ [-]")
    ax2.set_ylabel(r"$|\Psi - \Psi_{exact}|$ [deg]")
    for ax in (ax1, ax2):
        ax.set_xlabel(r"resolution $H/d_p$ [-]")
        ax.grid(alpha=0.3, which="both")
    ax1.set_title("modulus against Appendix A", fontsize=10)
    ax2.set_title("phase angle against Appendix A", fontsize=10)
    ax2.legend(fontsize=6, ncol=2)
    save(fig, args.output or "newtonian.png")


def plot_fields(args):
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Circle

    path = os.path.join(args.inputs[0], "fields_grid.csv")
    needed = ["x", "y", "region", "fe_Hx", "fe_Hy", "fe_Hmag", "sph_Hmag", "dHx", "dHy", "valid"]
    rows = read_table(path, needed, "./magchain fields CASE.prm --output DIR")
    xs = sorted({number(r["x"]) for r in rows})
    ys = sorted({number(r["y"]) for r in rows})
    ix = {x: i for i, x in enumerate(xs)}
    iy = {y: j for j, y in enumerate(ys)}
    shape = (len(ys), len(xs))
    hx, hy, hmag, dh = (np.full(shape, np.nan) for _ in range(4))
    cells = {}
    for r in rows:
        j, i = iy[number(r["y"])], ix[number(r["x"])]
        hx[j, i], hy[j, i], hmag[j, i] = number(r["fe_Hx"]), number(r["fe_Hy"]), number(r["fe_Hmag"])
        if r["valid"] in ("1", "true"):
            dh[j, i] = math.hypot(number(r["dHx"]), number(r["dHy"]))
        if r["region"] not in ("0", "fluid"):  # region 0: the fluid, k: cylinder k
            cells.setdefault(r["region"], []).append((number(r["x"]), number(r["y"])))
    # The walls hold phi = H0 y, so the mean of H_y over a period of the channel is H0.
    h0 = float(np.nanmean(hy))
    dx, dy = xs[1] - xs[0], ys[1] - ys[0]
    circles = [(np.mean([p[0] for p in pts]), np.mean([p[1] for p in pts]),
                math.sqrt(len(pts) * dx * dy / math.pi)) for pts in cells.values()]
    X, Y = np.meshgrid(np.array(xs) * 1e3, np.array(ys) * 1e3)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 6.4))
    image = ax1.pcolormesh(X, Y, hmag / h0, shading="auto", cmap="viridis")
    fig.colorbar(image, ax=ax1, label=r"$|H_{FE}|/H_0$ [-]", shrink=0.8)
    # field lines seeded on a row near the bottom wall, traced both ways (matplotlib >= 3.6)
    seeds = np.column_stack([np.linspace(X[0, 1], X[0, -2], 22),
                             np.full(22, Y[len(ys) // 7, 0])])
    ax1.streamplot(X, Y, hx, hy, color="w", linewidth=0.6, arrowsize=0.6, start_points=seeds,
                   integration_direction="both", density=4, broken_streamlines=False)
    ax1.set_title("FE field and field lines", fontsize=10)
    floor = max(np.nanmin(dh[dh > 0]) / h0, 1e-6) if np.any(dh > 0) else 1e-6
    image = ax2.pcolormesh(X, Y, np.where(dh > 0, dh / h0, np.nan), shading="auto",
                           cmap="magma", norm=LogNorm(vmin=max(floor, 1e-4),
                                                      vmax=max(np.nanmax(dh) / h0, 1e-3)))
    fig.colorbar(image, ax=ax2, label=r"$|H_{SPH} - H_{FE}|/H_0$ [-]", shrink=0.8)
    ax2.set_title("SPH minus FE", fontsize=10)
    for ax in (ax1, ax2):
        for (cx, cy, a) in circles:
            ax.add_patch(Circle((cx * 1e3, cy * 1e3), a * 1e3, fill=False, ec="k", lw=0.6))
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
    ax1.set_ylabel("y [mm]")
    save(fig, args.output or "fields.png")


def plot_sweep_forces(args):
    """The FE-SPH force difference of a forces sweep (case_force_error, one value per case)
    against a parameter column and against the case's CPU time."""
    path = args.inputs[0]
    if not os.path.exists(path):
        fail(f"{path} does not exist (run ./magchain sweep on a command = forces file first)")
    rows = read_table(path, ["case", "case_force_error", "cpu_time_s", args.x])
    if args.group not in rows[0]:
        fail(f"{path} has no column '{args.group}' (give --group COLUMN)")
    rows = [r for r in table_rows(args) if r["status"] == "completed"]
    cases = {}
    for r in rows:  # one row per cylinder: the case's values repeat
        cases.setdefault(r["case"], r)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    groups = {}
    for r in cases.values():
        groups.setdefault(r[args.group], []).append(r)
    for i, (g, members) in enumerate(sorted(groups.items(), key=lambda kv: number(kv[0]))):
        pts = sorted((number(r[args.x]), number(r["case_force_error"]), number(r["cpu_time_s"]))
                     for r in members)
        label = f"{args.group} = {g}"
        ax1.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", color=f"C{i % 10}",
                   label=label)
        ax2.loglog([p[2] for p in pts], [p[1] for p in pts], "o", color=f"C{i % 10}")
    ax1.set_xlabel(args.x)
    ax2.set_xlabel("CPU time of the case (FE + SPH) [s]")
    for ax in (ax1, ax2):
        ax.set_ylabel(r"max$_i |F_{sph,i} - F_{fe,i}|$ / max$_i |F_{fe,i}|$ [-]")
        ax.grid(alpha=0.3, which="both")
    ax1.legend(fontsize=6)
    save(fig, args.output or "sweep-forces.png")


def main(argv):
    parser = argparse.ArgumentParser(
        prog="magchain plot", description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("kind", choices=["lissajous", "history", "chain", "modulus", "moduli",
                                         "phases", "forces", "error-chi", "speed-error",
                                         "geometry", "table1", "newtonian", "fields",
                                         "sweep-forces", "time-to-solution", "free-chain"])
    parser.add_argument("inputs", nargs="*", help="run directories or a CSV table")
    parser.add_argument("--output", "-o", help="PNG file to write (default KIND.png)")
    parser.add_argument("--x", default="mason", help="x column for modulus, moduli, sweep-forces")
    parser.add_argument("--group", default="re_p", help="one curve per value of this column")
    parser.add_argument("--length", type=float, default=0.01, help="channel length L [m]")
    parser.add_argument("--height", type=float, default=0.025, help="channel height H [m]")
    parser.add_argument("--radius", type=float, default=0.00125, help="cylinder radius a [m]")
    parser.add_argument("--where", action="append", default=[], metavar="COLUMN=VALUE",
                        help="modulus/moduli/phases: only rows with this value (repeatable)")
    parser.add_argument("--full-only", action="store_true", help="forces: skip quick rows")
    args = parser.parse_args(argv)
    if args.kind not in ("forces", "error-chi", "speed-error", "table1",
                         "newtonian", "time-to-solution", "free-chain") and not args.inputs:
        parser.error(f"{args.kind} needs at least one input")
    if args.kind in ("modulus", "moduli", "phases"):
        if not os.path.exists(args.inputs[0]):
            sys.exit(f"magchain plot: error: {args.inputs[0]} does not exist")
        header = read_csv(args.inputs[0])[:1]
        for col in ([args.x] if args.kind != "phases" else []) + [args.group]:
            if header and col not in header[0]:
                sys.exit(f"magchain plot: error: {args.inputs[0]} has no column '{col}'")
    {"lissajous": plot_lissajous, "history": plot_history, "chain": plot_chain,
     "modulus": plot_modulus, "moduli": plot_moduli, "phases": plot_phases,
     "forces": plot_forces, "error-chi": plot_error_chi,
     "speed-error": plot_speed_error, "geometry": plot_geometry, "table1": plot_table1,
     "newtonian": plot_newtonian, "fields": plot_fields,
     "sweep-forces": plot_sweep_forces,
     "time-to-solution": plot_time_to_solution,
     "free-chain": plot_free_chain}[args.kind](args)


if __name__ == "__main__":
    main(sys.argv[1:])
