#!/usr/bin/python3
"""Plots and HTML page of a tuberflow validation report.

usage: /usr/bin/python3 plot_report.py DIR/report.json

Reads report.json (written by `tuberflow validate ...`, schema tuberflow-validation-report/1) and
writes next to it:
  measured_vs_simulated.png  every compared statistic per setting, measured +- sigma against the
                             first and the last stage of the error history
  residuals.png              normalised residuals r against every setting variable
  histograms_OBS.png         per setting, the measured and simulated distributions of a sampled
                             observable (KS p-values in the titles)
  candidates.png             the candidate effects: share of chi^2 explained and Delta BIC
  error_history.png          chi^2/dof per stage with the acceptance limits
  design.png                 validate design: the expected chi^2 gain of every grid setting alone,
                             per ordered pair (truth, rival), the proposed settings marked
  report.html                self-contained page (the PNGs embedded) with the failure table
Every file is written under a temporary name and renamed. Needs matplotlib (Debian:
python3-matplotlib; call /usr/bin/python3, a pyenv python may lack it).
"""
import base64
import html
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# colours of the stages (first = baseline, last = final) and of the measurement
MEASURED = "black"
FIRST = "#d62728"
LAST = "#1f77b4"
MIDDLE = "#7f7f7f"
DPI = 110


def finite(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


def fmt(x, digits=3):
    if x is None:
        return "n/a"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        if not math.isfinite(x):
            return "n/a"
        if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e5):
            return f"{x:.{digits - 1}e}"
        return f"{x:.{digits}g}"
    return str(x)


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=DPI)
    plt.close(fig)
    os.replace(tmp, path)
    return os.path.basename(path)


def term_key(r):
    return (r["observable"], r["statistic"])


def term_title(key):
    obs, stat = key
    return obs if stat == "value" else f"{obs} ({stat})"


def stage_style(i, n):
    if i == 0:
        return FIRST
    if i == n - 1:
        return LAST
    return MIDDLE


def plotted_stages(report):
    """The first and the last stage (one if there is only one)."""
    stages = report["stages"]
    return [stages[0]] if len(stages) == 1 else [stages[0], stages[-1]]


def flagged_settings(stage):
    return {(f["setting"], f["observable"]) for f in stage["comparison"]["flagged"]}


def error_bars(values, sigmas):
    """Asymmetric bars [lower, upper]: for a series of non-negative values (throughput, angular
    speeds) the lower bar stops at zero, where the quantity's range ends."""
    if all(v >= 0 for v in values):
        return [[min(s, v) for v, s in zip(values, sigmas)], list(sigmas)]
    return [list(sigmas), list(sigmas)]


def plot_measured_vs_simulated(report, out):
    stages = plotted_stages(report)
    keys = []
    for r in stages[0]["comparison"]["residuals"]:
        if term_key(r) not in keys:
            keys.append(term_key(r))
    if not keys:
        return None
    nset = len(report["settings"])
    fig, axes = plt.subplots(len(keys), 1, figsize=(max(8, 0.42 * nset + 3), 2.9 * len(keys)),
                             squeeze=False)
    for ax, key in zip(axes[:, 0], keys):
        offsets = [-0.2, 0.2] if len(stages) == 2 else [0.2]
        first = True
        for si, (stage, dx) in enumerate(zip(stages, offsets)):
            rs = [r for r in stage["comparison"]["residuals"] if term_key(r) == key]
            color = stage_style(si, len(stages)) if len(stages) == 2 else FIRST
            if first:
                measured = [r["measured"] for r in rs]
                ax.errorbar([r["setting"] for r in rs], measured,
                            yerr=error_bars(measured, [r["measured_sigma"] for r in rs]),
                            fmt="o", color=MEASURED,
                            ms=4, capsize=2, label="measured")
                first = False
            simulated = [r["simulated"] for r in rs]
            ax.errorbar([r["setting"] + dx for r in rs], simulated,
                        yerr=error_bars(simulated, [r["simulated_sigma"] for r in rs]),
                        fmt="s", color=color, ms=4,
                        capsize=2, mfc="none", label=f"simulated: {stage['name']}")
        # mark settings flagged in the last stage
        flags = flagged_settings(stages[-1])
        for s in range(nset):
            if (s, key[0]) in flags:
                ax.axvspan(s - 0.45, s + 0.45, color="#ffdd99", alpha=0.5, lw=0, zorder=0)
        ax.set_xlim(-0.7, nset - 0.3)
        ax.set_xticks(range(nset))
        ax.set_ylabel(term_title(key))
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8, ncol=3, loc="best")
    axes[-1, 0].set_xlabel("setting index (table in the report; shaded: flagged in the last stage)")
    fig.suptitle("Measured and simulated, per setting (error bars: 1 standard error)")
    fig.tight_layout()
    return save(fig, os.path.join(out, "measured_vs_simulated.png"))


# |Pearson correlation| of residuals with a setting variable shown in red: a clear trend
STRONG_CORRELATION = 0.5


def pearson(x, y):
    """Pearson correlation coefficient; None when undefined (fewer than 3 points, no spread)."""
    n = len(x)
    if n < 3:
        return None
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    if sxx <= 0 or syy <= 0:
        return None
    return sum((a - mx) * (b - my) for a, b in zip(x, y)) / math.sqrt(sxx * syy)


def plot_residuals(report, out):
    stages = plotted_stages(report)
    variables = report["setting_variables"]
    keys = []
    for r in stages[0]["comparison"]["residuals"]:
        if term_key(r) not in keys:
            keys.append(term_key(r))
    if not keys or not variables:
        return None
    thr = report["thresholds"]["residual_threshold"]
    values = [s["values"] for s in report["settings"]]
    fig, axes = plt.subplots(len(keys), len(variables),
                             figsize=(3.0 * len(variables) + 1, 2.4 * len(keys) + 0.8),
                             squeeze=False, sharey="row")
    for row, key in enumerate(keys):
        for col, var in enumerate(variables):
            ax = axes[row, col]
            xs_all = sorted({v[var] for v in values})
            span = (xs_all[-1] - xs_all[0]) if len(xs_all) > 1 else 1.0
            for si, stage in enumerate(stages):
                rs = [r for r in stage["comparison"]["residuals"] if term_key(r) == key]
                dx = (-0.012 if si == 0 else 0.012) * span if len(stages) == 2 else 0.0
                ax.plot([values[r["setting"]][var] + dx for r in rs], [r["r"] for r in rs],
                        "o" if si == 0 else "s", color=stage_style(si, len(stages)) if len(stages) == 2 else FIRST,
                        ms=4, mfc="none" if si else None, alpha=0.85, label=stage["name"])
            # a trend of the last stage's residuals with this variable hints at what is missing
            last = [r for r in stages[-1]["comparison"]["residuals"] if term_key(r) == key]
            corr = pearson([values[r["setting"]][var] for r in last], [r["r"] for r in last])
            if corr is not None:
                ax.set_title(f"corr {corr:+.2f}", loc="right", pad=2, fontsize=7,
                             color=FIRST if abs(corr) >= STRONG_CORRELATION else "black")
            ax.axhline(0, color="grey", lw=0.8)
            for y in (-thr, thr):
                ax.axhline(y, color="grey", lw=0.8, ls="--")
            ax.grid(alpha=0.3)
            if row == len(keys) - 1:
                ax.set_xlabel(var, fontsize=8)
            if col == 0:
                ax.set_ylabel(f"r: {term_title(key)}", fontsize=8)
            ax.tick_params(labelsize=7)
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="upper left", ncol=2, fontsize=7)
    fig.suptitle(f"Normalised residuals r = (sim - meas) / sigma against every setting variable "
                 f"(dashed: |r| = {fmt(thr)}; corr: Pearson correlation of the last stage's residuals, "
                 f"red when |corr| >= {STRONG_CORRELATION})", fontsize=10, x=0.55)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return save(fig, os.path.join(out, "residuals.png"))


def plot_histograms(report, out):
    stages = plotted_stages(report)
    names = []
    for d in stages[0]["comparison"]["distributions"]:
        if d["observable"] not in names:
            names.append(d["observable"])
    files = []
    for obs in names:
        per_stage = [{d["setting"]: d for d in s["comparison"]["distributions"] if d["observable"] == obs}
                     for s in stages]
        settings = sorted(per_stage[0])
        n = len(settings)
        cols = min(5, n)
        rows = math.ceil(n / cols)
        fig, axes = plt.subplots(rows, cols, figsize=(3.1 * cols, 2.5 * rows + 0.6), squeeze=False)
        for ax in axes.flat[n:]:
            ax.axis("off")
        for ax, s in zip(axes.flat, settings):
            d0 = per_stage[0][s]
            pool = list(d0["measured"])
            for ps in per_stage:
                if s in ps:
                    pool += ps[s]["simulated"]
            lo, hi = min(pool), max(pool)
            if hi <= lo:
                hi = lo + 1
            bins = [lo + (hi - lo) * i / 20 for i in range(21)]
            ax.hist(d0["measured"], bins=bins, density=True, color="#bbbbbb", edgecolor=MEASURED,
                    lw=0.6, label=f"measured (n={d0['n_measured']})")
            title = [f"#{s}"]
            for si, ps in enumerate(per_stage):
                if s not in ps:
                    continue
                d = ps[s]
                ax.hist(d["simulated"], bins=bins, density=True, histtype="step", lw=1.4,
                        color=stage_style(si, len(per_stage)) if len(per_stage) == 2 else FIRST,
                        label=f"{stages[si]['name']} (n={d['n_simulated']})")
                title.append(fmt(d["ks_p"], 2))
            ax.set_title(f"{title[0]}  KS p = {' / '.join(title[1:])}", fontsize=8)
            ax.tick_params(labelsize=7)
        axes[0, 0].legend(fontsize=6, loc="upper right")
        fig.suptitle(f"{obs}: measured and simulated distributions per setting "
                     f"(KS p-values: first / last stage)", fontsize=10)
        fig.tight_layout()
        files.append(save(fig, os.path.join(out, f"histograms_{obs}.png")))
    return files


def plot_candidates(report, out):
    diag = report.get("diagnosis")
    if not diag or not diag["candidates"]:
        return None
    cands = diag["candidates"]
    names = [f"{c['rank']}. {c['name']} (k={c['k']})" for c in cands][::-1]
    share = [100 * c["explained_share"] for c in cands][::-1]
    lin = [100 * c["linear_explained_share"] for c in cands][::-1]
    dbic = [c["delta_bic"] for c in cands][::-1]
    explains = [c["explains"] for c in cands][::-1]
    thr = report["thresholds"]["significant_delta_bic"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 0.6 * len(cands) + 1.9), sharey=True)
    y = list(range(len(cands)))
    colors = [LAST if e else MIDDLE for e in explains]
    a1.barh([v + 0.2 for v in y], share, height=0.38, color=colors, label="confirmed (rerun)")
    a1.barh([v - 0.2 for v in y], lin, height=0.38, color="none", edgecolor=MIDDLE, hatch="//",
            label="linearised prediction")
    for v, sh in zip(y, share):
        a1.text(max(sh, 0) + 1, v + 0.2, f"{fmt(sh)} %", va="center", fontsize=7)
    a1.set_yticks(y)
    a1.set_yticklabels(names, fontsize=8)
    a1.set_xlabel("share of the baseline chi^2 explained [%]")
    a1.set_xlim(min(0, min(share + lin)) - 5, 112)
    a1.axvline(0, color="grey", lw=0.8)
    a1.legend(fontsize=7, loc="lower right")
    a1.grid(axis="x", alpha=0.3)
    a2.barh(y, dbic, color=colors, height=0.6)
    a2.axvline(-thr, color=FIRST, ls="--", lw=1, label=f"Delta BIC = -{fmt(thr)}: significant below")
    a2.axvline(0, color="grey", lw=0.8)
    # linear within +-thr, logarithmic beyond: both the threshold and the huge values are readable
    a2.set_xscale("symlog", linthresh=thr)
    lo = min(dbic + [-thr])
    hi = max(dbic + [thr])
    a2.set_xlim(lo * 3 if lo < -thr else -3 * thr, hi * 3 if hi > thr else 3 * thr)
    for v, b in zip(y, dbic):
        a2.text(0, v, f" {fmt(b)} ", va="center", ha="left" if b < 0 else "right", fontsize=7)
    a2.set_xlabel("Delta BIC against the baseline, confirmed (symlog)")
    a2.legend(fontsize=7, loc="lower left")
    a2.grid(axis="x", alpha=0.3)
    fig.suptitle(f"Candidate effects, ranked by confirmed {diag['ranking'].upper()} "
                 f"(blue: explains the residual); verdict: {diag['verdict']}", fontsize=10)
    fig.tight_layout()
    return save(fig, os.path.join(out, "candidates.png"))


def plot_design(report, out):
    des = report.get("design")
    if not des or not des["grid"]:
        return None
    grid = des["grid"]
    order = {p["grid_index"]: i + 1 for i, p in enumerate(des["proposed"])}
    pairs = [(g["truth"], g["rival"]) for g in grid[0]["gain_alone"]]
    fig, ax = plt.subplots(figsize=(11, 0.32 * len(grid) * max(1, len(pairs) / 2) + 2.2))
    h = 0.8 / len(pairs)
    colors = [FIRST, LAST, MIDDLE, "tab:green", "tab:purple", "tab:brown"]
    for k, (t, w) in enumerate(pairs):
        y = [i - 0.4 + h * (k + 0.5) for i in range(len(grid))]
        ax.barh(y, [max(g["gain_alone"][k]["gain"], 1e-3) for g in grid], height=h,
                color=colors[k % len(colors)], label=f"{t} true: chi^2 rise of {w}")
        # the noise floor: what the model's own noise alone could add (design.h)
        ax.plot([max(g["gain_alone"][k]["noise_floor"], 1e-3) for g in grid], y, "|", color="black",
                markersize=7, label="noise floor" if k == 0 else None)
    # only the variables that vary over the grid tell the settings apart
    varying = [k for k in grid[0]["values"] if len({g["values"][k] for g in grid}) > 1]
    labels = []
    for i, g in enumerate(grid):
        mark = f"[{order[i]}] " if i in order else ""
        labels.append(mark + ", ".join(f"{k}={g['values'][k]:g}" for k in varying))
    ax.set_yticks(range(len(grid)))
    ax.set_yticklabels(labels, fontsize=7)
    for tick, i in zip(ax.get_yticklabels(), range(len(grid))):
        if i in order:
            tick.set_fontweight("bold")
    thr = report["thresholds"]["significant_delta_bic"]
    ax.axvline(thr, color="grey", ls="--", lw=1, label=f"{fmt(thr)} (significant Delta BIC)")
    ax.set_xscale("log")
    ax.set_xlabel("expected chi^2 gain of the setting alone, the rival refitted (log)")
    ax.invert_yaxis()
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(axis="x", alpha=0.3)
    ax.set_title("grid settings ([n] = proposed, in the order chosen)", fontsize=10)
    fig.tight_layout()
    return save(fig, os.path.join(out, "design.png"))


def plot_error_history(report, out):
    hist = report["error_history"]
    if not hist:
        return None
    x = list(range(len(hist)))
    v = [h["chi2_per_dof"] for h in hist]
    passes = [h["chi2_per_dof_at_pass_p"] for h in hist]
    fails = [h["chi2_per_dof_at_fail_p"] for h in hist]
    fig, ax = plt.subplots(figsize=(max(5.5, 2.2 * len(hist) + 1.5), 4.2))
    width = 0.55
    ax.bar(x, v, color=[stage_style(i, len(hist)) for i in x], width=width)
    ax.hlines(passes, [i - width / 2 for i in x], [i + width / 2 for i in x], color="green", lw=2,
              label=f"chi^2/dof at p = {fmt(report['thresholds']['pass_p_value'])} (passes below)")
    ax.hlines(fails, [i - width / 2 for i in x], [i + width / 2 for i in x], color="orange", lw=2,
              ls="--", label=f"chi^2/dof at p = {fmt(report['thresholds']['fail_p_value'])} (fails above)")
    ax.axhline(1, color="grey", lw=0.8, ls=":")
    log = max(v) / max(min(v), 1e-9) > 20
    if log:
        ax.set_yscale("log")
    for i, h in enumerate(hist):
        top = max(h["chi2_per_dof"], fails[i])
        ax.text(i, top * (1.12 if log else 1.03), f"{fmt(h['chi2_per_dof'])}  (p = {fmt(h['p_value'], 2)})",
                ha="center", va="bottom", fontsize=8)
    ax.set_xticks(x)
    ax.set_xticklabels([h["stage"] for h in hist], fontsize=8)
    ax.set_xlim(-0.8, len(hist) - 0.2)
    top = max(v + fails)
    if log:
        ax.set_ylim(min(v + passes) / 2, top * 6)
    else:
        ax.set_ylim(0, top * 1.35)
    ax.set_ylabel("chi^2 / dof")
    ax.set_title("Error history: chi^2 per degree of freedom of each stage", fontsize=10)
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return save(fig, os.path.join(out, "error_history.png"))


def table(headers, rows):
    h = "".join(f"<th>{html.escape(str(c))}</th>" for c in headers)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{h}</tr>{body}</table>"


def esc(x):
    return html.escape(fmt(x) if not isinstance(x, str) else x)


def image(out, name, alt):
    with open(os.path.join(out, name), "rb") as f:
        data = base64.b64encode(f.read()).decode("ascii")
    return (f'<figure><img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'
            f'<figcaption>{html.escape(alt)} (<a href="{html.escape(name)}">{html.escape(name)}</a>)'
            f"</figcaption></figure>")


def write_html(report, out, images):
    settings = report["settings"]
    parts = [f"<h1>tuberflow validation report: {esc(report['command'])}</h1>",
             f"<p class='summary'>{esc(report['summary'])}</p>",
             f"<p>data <code>{esc(report['data'])}</code>, model <code>{esc(report['model'])}</code>, "
             f"{report['ranks']} rank(s) in {report['groups']} group(s), {report['model_runs']} model runs; "
             f"verdict <b>{esc(report['verdict'])}</b></p>"]
    if report["fixed_overrides"]:
        parts.append("<p>overrides in every run: " + ", ".join(
            f"<code>{esc(o['key'])} = {esc(o['value'])}</code>" for o in report["fixed_overrides"]) + "</p>")

    parts.append("<h2>Error history</h2>")
    parts.append(table(["stage", "chi^2", "terms", "fitted", "dof", "chi^2/dof", "p-value", "overrides"],
                       [[esc(h["stage"]), esc(h["chi2"]), h["terms"], h["fitted_parameters"], esc(h["dof"]),
                         esc(h["chi2_per_dof"]), esc(h["p_value"]),
                         ", ".join(f"{esc(o['key'])} = {esc(o['value'])}" for o in s["overrides"])]
                        for h, s in zip(report["error_history"], report["stages"])]))
    rows = []
    for s in report["stages"]:
        for o in s["comparison"]["observables"]:
            rows.append([esc(s["name"]), esc(o["name"]), esc(o["kind"]), esc(o["chi2"]), o["terms"],
                         esc(o["chi2_per_term"]), esc(o["p_value"])])
    parts.append("<h3>chi^2 per observable</h3>" + table(
        ["stage", "observable", "kind", "chi^2", "terms", "chi^2/term", "p-value"], rows))

    rows = []
    for s in report["stages"]:
        for e in s["comparison"].get("model_form_error", []):
            stat = "" if e["statistic"] == "value" else " " + e["statistic"]
            rows.append([esc(s["name"]), esc(e["observable"] + stat), e["terms"], esc(e["chi2"]),
                         esc(e["delta"]), f"[{esc(e['lower'])}, {esc(e['upper'])}]" +
                         (" (chi^2 below chance: the stated uncertainties look too large)"
                          if e.get("below_chance") else "")])
    if rows:
        parts.append("<h3>Model-form error</h3><p>The discrepancy, in the observable's unit, that each "
                     "statistic needs beside its stated uncertainties for its chi^2 to equal its number "
                     "of terms (0: the uncertainties cover the residual), with its 95 % interval "
                     "(apps/validate/README.md, section 2).</p>" + table(
                         ["stage", "observable", "terms", "chi^2", "model-form error", "95 % interval"], rows))

    parts.append("<h2>Failures</h2>")
    th = report["thresholds"]
    parts.append(f"<p>A setting is flagged when a residual has |r| &gt; {esc(th['residual_threshold'])} or the "
                 f"KS p-value of a sampled observable is below {esc(th['ks_p_threshold'])}.</p>")
    for s in plotted_stages(report):
        flags = s["comparison"]["flagged"]
        parts.append(f"<h3>{esc(s['name'])}: {len(flags)} flagged</h3>")
        if flags:
            parts.append(table(["setting", "observable", "reason", "setting values"],
                               [[f["setting"], esc(f["observable"]), esc(f["reason"]), esc(f["label"])]
                                for f in flags]))

    diag = report.get("diagnosis")
    if diag:
        parts.append("<h2>Candidate effects</h2>")
        parts.append(f"<p>{esc(diag['message'])}</p>")
        parts.append(table(
            ["rank", "effect", "k", "parameters (confirmed)", "share explained", "linear share",
             "chi^2 confirmed", "chi^2/dof", "p-value", "Delta AIC", "Delta BIC", "explains",
             "terms left out of the signature"],
            [[c["rank"], esc(c["name"]) + "<br><small>" + esc(c["description"]) + "</small>", c["k"],
              "<br>".join(f"{esc(p['key'])} = {esc(p['confirmed_value'])}" for p in c["parameters"]),
              esc(100 * c["explained_share"]) + " %", esc(100 * c["linear_explained_share"]) + " %",
              esc(c["confirmed_chi2"]), esc(c["confirmed_chi2_per_dof"]), esc(c["confirmed_p_value"]),
              esc(c["delta_aic"]), esc(c["delta_bic"]), esc(c["explains"]),
              c.get("signature_dropped_terms", 0)] for c in diag["candidates"]]))

    cal = report.get("calibration")
    if cal:
        parts.append("<h2>Calibration</h2>")
        parts.append(f"<p>effect <b>{esc(cal['effect'])}</b>, {esc(cal['method'])}, "
                     f"{'converged' if cal['converged'] else 'not converged'} ({esc(cal['stop_reason'])}), "
                     f"{cal['model_runs']} model runs; chi^2 {esc(cal['initial_chi2'])} -&gt; {esc(cal['chi2'])} "
                     f"(chi^2/dof {esc(cal['chi2_per_dof'])}, p = {esc(cal['p_value'])}); "
                     f"standard errors scaled by {esc(cal['error_scale'])}</p>")
        parts.append(table(["parameter", "initial", "calibrated", "standard error", "bounds", "at bound"],
                           [[esc(p["key"]), esc(p["initial"]), esc(p["value"]), esc(p["standard_error"]),
                             f"[{esc(p['lower'])}, {esc(p['upper'])}]", esc(p["at_bound"])]
                            for p in cal["parameters"]]))

    des = report.get("design")
    if des:
        parts.append("<h2>Proposed settings (validate design)</h2>")
        parts.append(f"<p>grid <code>{esc(des['grid_file'])}</code>, {len(des['grid'])} settings; "
                     "cumulative expected chi^2 rise of the wrong candidate after refitting it to "
                     "all data (noise floor: what model noise alone would add)</p>")
        parts.append(table(["#", "setting", "cumulative gain per (truth: rival)"],
                           [[i + 1, esc(p["label"]), "<br>".join(
                               f"{esc(g['truth'])}: {esc(g['rival'])} +{esc(g['gain'])} "
                               f"(noise floor {esc(g['noise_floor'])})" for g in p["cumulative_gain"])]
                            for i, p in enumerate(des["proposed"])]))

    parts.append("<h2>Plots</h2>")
    parts.extend(image(out, name, alt) for name, alt in images)

    parts.append("<h2>Settings</h2>")
    variables = report["setting_variables"]
    parts.append(table(["#", "data line"] + variables,
                       [[s["index"], s["line"]] + [esc(s["values"][v]) for v in variables] for s in settings]))
    th_rows = [[esc(k), esc(v)] for k, v in th.items()]
    parts.append("<h2>Thresholds</h2>" + table(["threshold", "value"], th_rows))

    style = ("body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em;color:#222}"
             "table{border-collapse:collapse;margin:0.5em 0 1em 0;font-size:0.85em}"
             "td,th{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}"
             "th{background:#eee}.summary{font-size:1.15em;font-weight:bold;background:#f4f4ff;padding:0.5em}"
             "img{max-width:100%;border:1px solid #ddd}figure{margin:1em 0}")
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>tuberflow validation report</title>"
            f"<style>{style}</style></head><body>" + "\n".join(parts) + "</body></html>\n")
    path = os.path.join(out, "report.html")
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(path + ".tmp", path)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_report.py DIR/report.json")
    with open(sys.argv[1], encoding="utf-8") as f:
        report = json.load(f)
    out = os.path.dirname(os.path.abspath(sys.argv[1]))
    images = []
    name = plot_error_history(report, out)
    if name:
        images.append((name, "chi^2/dof per stage of the error history"))
    name = plot_measured_vs_simulated(report, out)
    if name:
        images.append((name, "measured against simulated per setting"))
    name = plot_residuals(report, out)
    if name:
        images.append((name, "normalised residuals against every setting variable"))
    for name in plot_histograms(report, out):
        images.append((name, "distributions of a sampled observable per setting"))
    name = plot_candidates(report, out)
    if name:
        images.append((name, "candidate ranking"))
    name = plot_design(report, out)
    if name:
        images.append((name, "expected gain of every grid setting (validate design)"))
    write_html(report, out, images)


if __name__ == "__main__":
    main()
