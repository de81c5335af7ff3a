"""``turnout-wear dynamics``: run the train over a turnout route and save the time histories."""

from __future__ import annotations

from pathlib import Path

import click
import numpy as np

from turnout_wear.dynamics.irregularity import SPECTRA, read_irregularity, synthesise
from turnout_wear.dynamics.time_step import auto_time_step
from turnout_wear.errors import ScenarioError
from turnout_wear.simulation.workers import check_workers, fork_map
from turnout_wear.vehicle.params import load_train

# The stage modules (dynamics.routes, dynamics.simulate, plotting) are imported inside the commands, not
# here: each costs 0.5-2 s to import (numba-compiled kernels, scipy, matplotlib), which every `turnout-wear
# --help` would pay; so is tqdm (with tqdm.auto about 60 ms).


def _plot(ds, outdir: Path) -> list[Path]:
    """A few overview figures (lateral displacement, wheel loads, Y/Q) against the route position."""
    from turnout_wear.plotting import subplots

    outdir.mkdir(parents=True, exist_ok=True)
    files = []
    x = ds["x_m"].values
    panels = (
        ("ws_y_rel_mm", "wheelset lateral displacement (mm)", "wheelset"),
        ("Q_N", "vertical wheel force Q (N)", "wheel"),
        ("Y_over_Q", "derailment quotient Y/Q", "wheel"),
    )
    for var, ylabel, dim in panels:
        fig, ax = subplots(figsize=(8, 4))
        vals = ds[var].values
        labels = ds[dim].values
        for j in range(min(4 if dim == "wheelset" else 4, vals.shape[1])):
            xj = x[:, 2 * j] if dim == "wheelset" else x[:, j]
            ax.plot(xj, vals[:, j], lw=0.8, label=str(labels[j]))
        ax.set_xlabel("x along route (m)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{ds.attrs['route']} route, {ds.attrs['speed_kmh']:.0f} km/h, {ds.attrs['model']} model")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        f = outdir / f"{var}.png"
        fig.tight_layout()
        fig.savefig(f, dpi=120)
        files.append(f)
    return files


@click.command("dynamics")
@click.option("--route", type=click.Choice(["straight", "diverging"]), default="straight", show_default=True)
@click.option("--speed-kmh", type=float, default=350.0, show_default=True, help="Train speed (km/h).")
@click.option("--model", type=click.Choice(["traction", "traditional"]), default="traction", show_default=True,
              help="traction: running resistance balanced by traction torque; traditional: coasting.")
@click.option("--out", "out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="NetCDF output file.")
@click.option("--plot", "plot_dir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Write overview figures (PNG) to this directory.")
@click.option("--vehicle", default="crh380a", show_default=True, help="Built-in parameter set or TOML file.")
@click.option("--cars", type=int, default=4, show_default=True, help="Number of cars of the unit to run.")
@click.option("--turnout", default="CN18", show_default=True, help="Built-in turnout.")
@click.option("--tables", type=click.Choice(["auto", "analytic"]), default="auto", show_default=True)
@click.option("--creep-law", type=click.Choice(["shen_hedrick_elkins", "kalker_linear", "polach"]),
              default="shen_hedrick_elkins", show_default=True)
@click.option("--mu", type=float, default=0.35, show_default=True,
              help="Coefficient of friction (the scenario default contact.friction, the paper's f = 0.35).")
@click.option("--dt", type=click.FloatRange(1e-6, 1e-3), default=None,
              help="Integration step (s); default chosen from the speed (2e-4 s at 350 km/h, 3.3e-4 s at 80 km/h).")
@click.option("--dt-out", type=float, default=1e-3, show_default=True, help="Output interval (s).")
@click.option("--t-end", type=float, default=None, help="Simulated time (s); default: whole route.")
@click.option("--irregularity", default=None,
              help="Track irregularity: german_low, german_high, or a CSV file "
                   "(x_m, left_y_mm, left_z_mm, right_y_mm, right_z_mm).")
@click.option("--seed", type=int, default=0, show_default=True, help="Random phases of a synthesised irregularity.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@click.option("--workers", type=click.IntRange(0, 256), default=0, show_default=True,
              help="Processes building the route's contact tables (0: the available CPUs, at most 4).")
def dynamics(route, speed_kmh, model, out, plot_dir, vehicle, cars, turnout, tables, creep_law, mu, dt, dt_out,
             t_end, irregularity, seed, quiet, workers):
    """Run the CRH380A-type unit over a turnout route; save time histories as NetCDF."""
    from tqdm import tqdm

    from turnout_wear.dynamics.routes import route_setup
    from turnout_wear.dynamics.simulate import save_result, simulate

    if not speed_kmh > 0:
        raise ScenarioError("speed_kmh", f"must be > 0, got {speed_kmh!r}")
    train = load_train(vehicle)
    if not 1 <= cars <= train.n_cars:
        raise ScenarioError("cars", f"must be between 1 and {train.n_cars}, got {cars}")
    n_workers = check_workers(workers)
    setup = route_setup(route, turnout=turnout, tables=tables,
                        map_fn=lambda fn, items: fork_map(fn, items, n_workers))
    V = speed_kmh / 3.6
    length_train = cars * train.vehicle.geometry.car_length
    if t_end is None:
        t_end = (setup.x_end - setup.x_start + 15.0 + length_train) / V
    irr = None
    if irregularity is not None:
        if irregularity in SPECTRA:
            irr = synthesise(np.arange(setup.x_start - 150.0, setup.x_end + 50.0, 0.05), irregularity, seed=seed)
        else:
            irr = read_irregularity(irregularity)
    bar = tqdm(total=round(t_end, 4), unit="s sim", disable=quiet, leave=False,
               bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s sim [{elapsed}<{remaining}]")
    try:
        ds = simulate(train, setup.tables, speed_kmh, model=model, route=route, kappa=setup.kappa,
                      t_end=t_end, x_front_start=setup.x_start - 10.0,
                      dt=dt or auto_time_step(speed_kmh / 3.6, dt_out), dt_out=dt_out,
                      creep_law=creep_law, mu=mu, n_cars=cars, tables_label=setup.label,
                      progress=bar.update, irregularity=irr)
    finally:
        bar.close()
    ds.attrs["turnout"] = turnout
    ds.attrs["irregularity"] = irregularity or "none"
    out.parent.mkdir(parents=True, exist_ok=True)
    save_result(ds, out)
    rtf = ds.attrs["sim_time_s"] / max(ds.attrs["wall_time_s"], 1e-9)
    click.echo(f"wrote {out}: {ds.sizes['time_s']} samples, {ds.attrs['sim_time_s']:.3f} s simulated in "
               f"{ds.attrs['wall_time_s']:.2f} s (real-time factor {rtf:.2f}); tables: {setup.label}")
    if plot_dir is not None:
        for f in _plot(ds, plot_dir):
            click.echo(f"wrote {f}")
