"""``dihw eddy``: eddy-current dampers (thin layer over :mod:`dihw.eddy` and :mod:`dihw.study`)."""

from __future__ import annotations

import json
import math

import click

__all__ = ["group"]


@click.group("eddy")
def group() -> None:
    """Eddy-current dampers: assumptions, quasi-3-D low-speed damping, parameter studies."""


@group.command("assumptions")
@click.argument("design", type=click.Path(dir_okay=False))
def assumptions(design: str) -> None:
    """List every assumption made for DESIGN.toml (defaults filled in, model simplifications)."""
    from dihw.eddy import list_assumptions, load_design

    for line in list_assumptions(load_design(design)):
        click.echo(f"- {line}")


def _clean(obj):
    if isinstance(obj, float) and math.isnan(obj):
        return None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    if hasattr(obj, "item"):
        return _clean(obj.item())
    return obj


@group.command("quasi3d")
@click.argument("design", type=click.Path(dir_okay=False))
@click.option("--refine", type=float, default=1.0, show_default=True,
              help="Mesh refinement factor (2 halves the element sizes).")
@click.option("--order", type=click.IntRange(1, 2), default=2, show_default=True,
              help="Element order of the current-flow potential.")
@click.option("--field", type=click.Choice(["smooth", "uniform"]), default="smooth",
              show_default=True, help="Field for c_rot: charged-face (with fringe) or "
              "footprint-uniform.")
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
def quasi3d(design: str, refine: float, order: int, field: str, as_json: bool) -> None:
    """Low-speed damping of DESIGN.toml from the disc-plane current-flow model."""
    from dihw.eddy import design_damping, list_assumptions, load_design

    d = load_design(design)
    result = design_damping(d, refine=refine, order=order, field=field)
    if as_json:
        out = result.to_dict()
        out["assumptions"] = list_assumptions(d)
        click.echo(json.dumps(_clean(out), indent=2))
        return
    q = result.quasi3d
    rows = [
        ("c_rot (disc-plane, low speed)", result.c_rot, "N·m·s/rad"),
        ("c_trans = r² c_rot", result.c_trans, "N·s/m"),
        ("c_rot, footprint-uniform field", q.c_rot, "N·m·s/rad"),
        ("fringe = smooth / uniform", result.fringe, "-"),
        ("c_local (no closure round the ends)", q.c_local, "N·m·s/rad"),
        ("c_section (unrolled section, r_m)", q.c_section, "N·m·s/rad"),
        ("closure = c_uniform / c_local", q.closure, "-"),
        ("geometry = c_local / c_section", q.geometry, "-"),
        ("scale = c_uniform / c_section", q.scale, "-"),
    ]
    rows += [(f"B_z mean, footprint {i}", r.bz, "T") for i, r in enumerate(result.layout.regions)]
    for name, value, unit in rows:
        click.echo(f"{name:40s} {value:12.6g} {unit}")
    click.echo(f"mesh: {q.n_elements} triangles, {q.n_dofs} DOFs (P{order})")


@group.command("study")
@click.argument("study", type=click.Path(dir_okay=False))
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False),
              help="Output folder (results.sqlite, summary.csv); re-running resumes.")
@click.option("--workers", type=click.IntRange(0), default=None,
              help="Local worker processes (default: CPU count; 0: in this process).")
@click.option("--scheduler", default=None, help="Dask distributed scheduler address.")
@click.option("--no-progress", is_flag=True, help="Hide the progress bar.")
def study(study: str, out_dir: str, workers: int | None, scheduler: str | None,
          no_progress: bool) -> None:
    """Run (or resume) the parameter study STUDY.toml."""
    from dihw.study import load_study, run_study

    outcome = run_study(load_study(study), out_dir, workers=workers, scheduler=scheduler,
                        progress=not no_progress)
    click.echo(f"{outcome.total} cases: {outcome.skipped} already stored, {outcome.ran} run; "
               f"results in {outcome.store}")
