"""Flywheel inerters: transmissions, flywheels and design-space enumeration."""

from dihw.flywheel.disc import AnnularDisc, disc_inertia, disc_mass, disc_peak_hoop_stress
from dihw.flywheel.transmission import BallScrew, GearTrain, Hydraulic, RackPinion, Transmission

__all__ = [
    "AnnularDisc",
    "BallScrew",
    "GearTrain",
    "Hydraulic",
    "RackPinion",
    "Transmission",
    "disc_inertia",
    "disc_mass",
    "disc_peak_hoop_stress",
]
