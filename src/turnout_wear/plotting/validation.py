"""Figure of a validation: measured against predicted wear depth, and the profiles (as the paper's
Fig. 12). Matplotlib is imported inside the function (Agg backend)."""

from __future__ import annotations

from pathlib import Path

from matplotlib.patches import Rectangle

from turnout_wear.plotting import subplots


def plot_validation(report, path: str | Path, dpi: int = 150) -> Path:
    """Draw a :class:`~turnout_wear.validation.validate.ValidationReport` to a PNG file.

    Left: wear depth against lateral position (mm), predicted and measured, with both wear ranges
    and the common comparison grid shaded. Right: the new, the aligned measured and (if present) the
    predicted worn profile of the section's head (mm), with the alignment's reference regions.

    Parameters
    ----------
    report : ValidationReport
    path : path
        Output PNG file (its directory must exist).
    dpi : int
        Resolution.

    Returns
    -------
    Path
        The file written.
    """
    path = Path(path)
    fig, (ax1, ax2) = subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    r = report
    x = r.y if r.abscissa == "y" else r.s
    ax1.axvspan(r.grid[0] * 1e3, r.grid[-1] * 1e3, color="0.92", label="comparison grid")
    ax1.plot(x * 1e3, r.depth_predicted * 1e3, "C0-", label=f"predicted ({r.model or 'model'})")
    ax1.plot(x * 1e3, r.depth_measured * 1e3, "C3-", label="measured")
    for rng, color in ((r.range_predicted, "C0"), (r.range_measured, "C3")):
        if rng is not None:
            for v in rng:
                ax1.axvline(v * 1e3, color=color, ls=":", lw=0.8)
    ax1.set_xlabel("lateral position y (mm)" if r.abscissa == "y" else "arc length s of the new profile (mm)")
    ax1.set_ylabel("wear depth (mm)")
    ax1.set_title(
        f"{r.section}, {r.tonnage_Mt:g} Mt: MAE {r.mae * 1e3:.3f} mm, RMSE {r.rmse * 1e3:.3f} mm, "
        f"R$^2$ {r.r2:.2f}, ratio {r.depth_ratio * 100:.1f} %",
        fontsize=9,
    )
    lo = min(r.grid[0], x[0]) * 1e3
    hi = max(r.grid[-1], x[-1]) * 1e3
    ax1.set_xlim(lo, hi)
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)

    ax2.plot(r.new.y * 1e3, r.new.z * 1e3, "k-", lw=1.0, label="new")
    ax2.plot(r.measured_aligned.y * 1e3, r.measured_aligned.z * 1e3, "C3-", lw=0.8, label="measured (aligned)")
    if r.predicted_worn is not None:
        ax2.plot(r.predicted_worn.y * 1e3, r.predicted_worn.z * 1e3, "C0--", lw=0.8, label="predicted worn")
    for i, (y0, y1, z0, z1) in enumerate(r.alignment.regions):
        ax2.add_patch(
            Rectangle(
                (y0 * 1e3, z0 * 1e3),
                (y1 - y0) * 1e3,
                (z1 - z0) * 1e3,
                fill=False,
                ls=":",
                ec="C2",
                label="reference region" if i == 0 else None,
            )
        )
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.set_xlabel("y (mm)")
    ax2.set_ylabel("z (mm)")
    ax2.set_title(
        f"alignment: {r.alignment.angle * 1e3:.2f} mrad, dy {r.alignment.dy * 1e3:.3f} mm, "
        f"dz {r.alignment.dz * 1e3:.3f} mm, rms {r.alignment.rms_residual * 1e6:.2f} um",
        fontsize=9,
    )
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.savefig(path, dpi=dpi)
    return path
