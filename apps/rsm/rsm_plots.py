#!/usr/bin/python3
"""usage: rsm_plots.py DIR/rsm.json PLOT_DIR

Plots of a `tuberflow rsm` result (needs matplotlib; run with Debian's /usr/bin/python3):
  PLOT_DIR/<response>__<factor1>__<factor2>.png  response surface (3D) and contour map over a factor
      pair, the other factors held at the desirability optimum (marked with a red star);
  PLOT_DIR/fit__<response>.png  observed against predicted for every run.
Each file is written under a temporary name and renamed. Axes are in real units."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def predict(model, z):
    """The coded quadratic at points z (shape (..., k))."""
    k = len(model["linear"])
    inter = np.array(model["interaction"], dtype=float).reshape(k, k)
    y = np.full(z.shape[:-1], float(model["intercept"]))
    for i in range(k):
        y = y + model["linear"][i] * z[..., i] + model["square"][i] * z[..., i] ** 2
        for j in range(i + 1, k):
            y = y + inter[i, j] * z[..., i] * z[..., j]
    return y


def save(fig, path):
    tmp = path + ".part"
    fig.savefig(tmp, format="png", dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    result = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    factors = list(result["factors"].items())  # [(name, {low, high, centre, half_range, symbol})]
    k = len(factors)
    optimum = result["optimum"]
    z_opt = np.array([optimum["coded"][name] for name, _ in factors])
    written = []
    n = 61
    grid = np.linspace(-1.0, 1.0, n)
    for response, fit in result["fits"].items():
        model = fit["coded_model"]
        for i in range(k):
            for j in range(i + 1, k):
                (ni, fi), (nj, fj) = factors[i], factors[j]
                zi, zj = np.meshgrid(grid, grid)
                z = np.broadcast_to(z_opt, (n, n, k)).copy()
                z[..., i], z[..., j] = zi, zj
                y = predict(model, z)
                xi = fi["centre"] + zi * fi["half_range"]
                xj = fj["centre"] + zj * fj["half_range"]
                held = ", ".join(
                    f"{name} = {f['centre'] + z_opt[m] * f['half_range']:.4g}"
                    for m, (name, f) in enumerate(factors) if m not in (i, j))
                fig = plt.figure(figsize=(12, 5))
                fig.suptitle(f"{response}  (R² = {fit['r_squared']:.3f}; {held or 'no other factors'})",
                             fontsize=11)
                ax = fig.add_subplot(1, 2, 1, projection="3d")
                ax.plot_surface(xi, xj, y, cmap="viridis", linewidth=0, antialiased=True, alpha=0.9)
                ax.contour(xi, xj, y, levels=12, cmap="viridis", offset=y.min(), linewidths=0.8)
                ax.set_zlim(y.min(), y.max())
                ax.set_xlabel(f"{fi['symbol']}: {ni}")
                ax.set_ylabel(f"{fj['symbol']}: {nj}")
                ax.set_zlabel(response)
                ax.view_init(elev=28, azim=-125)
                ax.tick_params(labelsize=7)
                ax2 = fig.add_subplot(1, 2, 2)
                cs = ax2.contourf(xi, xj, y, levels=16, cmap="viridis")
                lines = ax2.contour(xi, xj, y, levels=8, colors="k", linewidths=0.6)
                ax2.clabel(lines, fmt="%.4g", fontsize=7)
                fig.colorbar(cs, ax=ax2, label=response)
                xo = fi["centre"] + z_opt[i] * fi["half_range"]
                yo = fj["centre"] + z_opt[j] * fj["half_range"]
                ax2.plot([xo], [yo], "r*", markersize=16, markeredgecolor="w", clip_on=False, zorder=5)
                ax2.set_title(f"red star: desirability optimum (D = {optimum['desirability']:.3f})",
                              fontsize=9)
                ax2.set_xlabel(f"{fi['symbol']}: {ni}")
                ax2.set_ylabel(f"{fj['symbol']}: {nj}")
                fig.tight_layout()
                path = os.path.join(out, f"{response}__{ni}__{nj}.png")
                save(fig, path)
                written.append(path)
        fig, ax = plt.subplots(figsize=(5, 5))
        obs, pred = np.array(fit["observed"]), np.array(fit["fitted"])
        lo, hi = min(obs.min(), pred.min()), max(obs.max(), pred.max())
        pad = 0.05 * (hi - lo)
        ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "k--", linewidth=0.8)
        ax.plot(pred, obs, "o", color="tab:blue")
        ax.set_xlabel(f"predicted {response}")
        ax.set_ylabel(f"observed {response}")
        ax.set_title(f"R² = {fit['r_squared']:.3f}, adj. {fit['adjusted_r_squared']:.3f}, "
                     f"pred. {fit['predicted_r_squared'] if fit['predicted_r_squared'] is None else round(fit['predicted_r_squared'], 3)}",
                     fontsize=9)
        fig.tight_layout()
        path = os.path.join(out, f"fit__{response}.png")
        save(fig, path)
        written.append(path)
    print(f"plots: {len(written)} PNG files in {out}")


if __name__ == "__main__":
    main()
