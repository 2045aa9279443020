"""``dihw flywheel``: size flywheel inerters (thin layer over :mod:`dihw.flywheel`)."""

from __future__ import annotations

import click

__all__ = ["group"]


@click.group("flywheel")
def group() -> None:
    """Flywheel inerter design: transmissions, flywheels, design-space enumeration."""
