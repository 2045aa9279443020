"""README's numbers are pinned: each is asserted by a named test, produced by a named
benchmark, an input, or marked approximate in the text.

Every ``## `` section of README.md has a registry here (``REGISTRY``, keyed by the start of
its heading): a new section fails until it is registered. Every number in a section's prose
and tables (code blocks and code spans left out) must be, in that section's registry, one of

* ``Asserted(ref, literal)``: a computed result asserted by the test ``"file::function"``; the
  check is that ``literal`` (the number as that test writes it: ``"146"`` mm is ``0.146`` in
  a test that works in m) occurs in that function's code (its decorators count, its
  comments and docstring do not), so a renamed test or a changed number breaks here;
* ``Bench(script, literal)``: produced by ``benchmarks/<script>``; the check is that the
  script exists and ``literal`` occurs in benchmarks/README.md under that script's heading;
* ``Input(what)``: an input, a definition, a setting or a tolerance, with what it is;
* ``Approx(what)``: a measured value the text itself calls approximate or one-off; the check
  is that its paragraph (for a table: the table or the paragraph introducing it) says
  "about", "approximate", "≈", "~", "measured once", "measured then", "one run" or
  "not re-run".

A number the text marks approximate where it stands ("about 65 s", "≈ 9800 A", "~8 s",
"about 5–10 s", "about 0.1 / 0.2") needs no entry. Registries are per section, so the same
digits can mean different things in two sections; the section's owner extends its own dict.
"""

from __future__ import annotations

import ast
import io
import re
import tokenize
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Asserted:
    """Asserted by the test ``ref`` ("file::function") whose source holds ``literal``."""

    ref: str
    literal: str


@dataclass(frozen=True)
class Bench:
    """Produced by ``benchmarks/<script>``; ``literal`` is in benchmarks/README.md under it."""

    script: str
    literal: str


@dataclass(frozen=True)
class Input:
    """An input, definition, setting or tolerance (``what`` says which)."""

    what: str


@dataclass(frozen=True)
class Approx:
    """A one-off measured value that the README text calls approximate near the number."""

    what: str


Entry = Asserted | Bench | Input | Approx


# --- references used by several entries -------------------------------------------------

_FLYWHEEL_ENUM = "test_flywheel_enumeration.py::"
_RACK = _FLYWHEEL_ENUM + "test_rack_pinion_range_and_selection"
_BALL = _FLYWHEEL_ENUM + "test_ball_screw_study_formula_reproduces_published"
_BALL_PHYS = _FLYWHEEL_ENUM + "test_ball_screw_physical_formula_is_infeasible_and_says_why"
_REFINE = "test_flywheel_refine.py::test_refinement_meets_the_target_and_is_the_closed_form_optimum"
_FEM_VERIFY = "test_fem_cli.py::test_verify_all_cases_json"
_AGROS = "test_fem_agros_electromagnet.py::test_against_the_published_values_with_newton_reported"
_MAIN_JOB = "test_pipeline_run.py::test_readme_example_numbers"
_OPTIMISED = "one measured dihw optimise run, not re-run by a test (README: approximate)"
_RP = "test_eddy_curve.py::test_readme_numbers_rack_pinion"
_BS = "test_eddy_curve.py::test_readme_numbers_ball_screw"
_3D = "test_eddy_curve.py::test_readme_numbers_3d_model"
_DEFAULT = "test_eddy_curve.py::test_readme_numbers_default_model"
_RP_STUDY = "test_eddy_section_trends.py::test_full_rack_pinion_magnet_study"
_BS_STUDY = "eddy_section_study.py"  # the ball-screw magnet study is in this benchmark
_THEN = "the section model's, measured before issue 11 (README: measured then, not re-run)"
_STEP = "test_vehicle_study_step.py::"
_SPRING = "test_rig_static.py::test_real_spring_outlier_flagged_robust_near_26_3"
_GEAR = "test_vehicle_controllers.py::test_energy_balance_with_inerter_and_gear_mass"
_WOUND = "test_eddy_coil_design.py::test_wound_coil_base_gives_the_study_value"
_CONVERSIONS = "test_eddy_fit.py::test_transmission_conversions_reproduce_the_study"

# --- the sections ------------------------------------------------------------------------

SETUP: dict[str, Entry] = {
    "2": Bench("pipeline_example.py", "20.2"),  # "under 2 minutes on a 2-core machine"
}

MAIN_JOB: dict[str, Entry] = {
    "0": Input("0–100 rad/s fit range start; seed=0"),
    "2": Input("stage numbers, [2/5] in the log; the coil map's 2 A; 2 workers"),
    "3": Input("stage (3); quasi-3-D; 3 min"),
    "4": Asserted(_MAIN_JOB, "4"),  # strut speeds of 4 m/s; also stage (4)
    "5": Asserted(_MAIN_JOB, "-5"),  # the step heave RMS by 5 %; also stage (5), 5 generations
    "7": Input("the 7-DOF full car; 7 FEM speeds over the fit range (FEM_SPEEDS)"),
    "10": Input("the ±10 % damping tolerance; 10 generations"),
    "11": Input("issue 11"),
    "12": Input("the default NSGA-II population; 3 min 12 s; 12 checks pass (" + _OPTIMISED + ")"),
    "100": Asserted("test_flywheel_transmission.py::test_ratios_are_the_study_formulas", "100.0"),
    "256": Input("SHA-256, the checksum's name"),
    "6.0199": Asserted(
        "test_flywheel_transmission.py::test_inertance_and_damping_scale_with_ratio_squared",
        "6.0199",
    ),
    "0.2218": Asserted(_RACK, "0.2218"),
    "484": Asserted(_MAIN_JOB, "484"),
    "0.9965": Asserted(_MAIN_JOB, "0.9965"),
    "315": Asserted(_MAIN_JOB, "315"),
    "7.3": Asserted(_MAIN_JOB, "7.3"),
    "12.4": Asserted(_MAIN_JOB, "12.4"),
    "1.5": Asserted(_MAIN_JOB, "1.5"),
    "2.5": Asserted(_MAIN_JOB, "2.5"),
    # the full car within 1 %; also stage numbers, 1 m/s design strut speed, the objective's ≤ 1
    "1": Asserted(_MAIN_JOB, "0.01"),
    "3.2": Asserted(_MAIN_JOB, "3.2"),
    "2296": Asserted(_MAIN_JOB, "2296"),
    "461": Approx("the section model's c_trans of the example, " + _THEN),
    "464": Input("the study's c_trans, N·s/m (published, not computed here)"),
    "1500": Input("the example's damping target and the car's damper, N·s/m"),
    "11.7": Approx("the section model's bend against the low-speed model, %, " + _THEN),
    "15.3": Asserted(_MAIN_JOB, "15.3"),
    "3.8": Asserted(_MAIN_JOB, "3.8"),
    "2.0046": Asserted(_MAIN_JOB, "2.0046"),
    "60": Input("designs in the default run, 12 x 5"),
    "160": Input("designs in the larger run, 16 x 10"),
    "2026": Input("the re-run's date, 2026-12-17"),
    "17": Input("the re-run's date, 2026-12-17"),
    "15": Input("load average 12–15 during the re-run"),
    "540": Input("best damping of the default run, N·s/m (" + _OPTIMISED + ")"),
    "1590": Input("the quasi3d loop's rating, N·s/m (" + _OPTIMISED + ")"),
    "1283": Input("that design's FEM-curve damping, N·s/m (" + _OPTIMISED + ")"),
    "−14.5": Input("1283 against 1590, % (" + _OPTIMISED + ")"),
    "67": Input("the 16 x 10 run's wall time at load 12–15, min (" + _OPTIMISED + ")"),
    "19": Input("designs of that run meeting both targets (" + _OPTIMISED + ")"),
    "146.8": Input("chosen d_o, mm (" + _OPTIMISED + ")"),
    "5.02": Input("chosen t, mm (" + _OPTIMISED + ")"),
    "20.3": Input("chosen pinion, mm (" + _OPTIMISED + ")"),
    "33.9": Input("chosen magnet span, deg (" + _OPTIMISED + ")"),
    "19.6": Input("chosen magnet height, mm (" + _OPTIMISED + ")"),
    "27.6": Input("chosen footprint inner radius, mm (" + _OPTIMISED + ")"),
    "71.4": Input("chosen footprint outer radius, mm (" + _OPTIMISED + ")"),
    "1.34": Input("chosen gap, mm (" + _OPTIMISED + ")"),
    "0.98": Input("chosen device mass, kg (" + _OPTIMISED + ")"),
    "0.225": Input("chosen flywheel mass, kg (" + _OPTIMISED + ")"),
    "0.755": Input("chosen magnets' mass, kg (" + _OPTIMISED + ")"),
    "6.00": Input("chosen inertance, kg (" + _OPTIMISED + ")"),
    "1617": Input("chosen c_trans in the loop, N·s/m (" + _OPTIMISED + ")"),
    "1624": Input("chosen c_trans from the pipeline's curve, N·s/m (" + _OPTIMISED + ")"),
    "8.3": Input("1624 against 1500, % (" + _OPTIMISED + ")"),
    "13": Input("checks of the chosen design's run, 12 pass (" + _OPTIMISED + ")"),
    "0.1673": Input("chosen design's fitted c_rot, N·m·s/rad (" + _OPTIMISED + ")"),
    "15.9": Input("its bend against the low-speed c_rot, % (" + _OPTIMISED + ")"),
    "0.1989": Input("its low-speed c_rot, N·m·s/rad (" + _OPTIMISED + ")"),
}

OTHER_COMMANDS: dict[str, Entry] = {
    "3": Input("quasi-3-D, 3-D: model names"),
    "7": Input("the 7-DOF full car"),
    "10": Input("the 10-DOF handling model"),
}

RELIABILITY: dict[str, Entry] = {
    "8": Input("UTF-8, the encoding's name"),
    "400": Input("a hostile input: 400-digit numbers"),
    "1": Input("exit code 1"),
    "2": Input("exit code 2; a 2-core machine"),
    "5": Asserted("test_errors.py::test_the_counts_readme_states", "5.0"),
    "10": Asserted("test_errors.py::test_the_counts_readme_states", "10"),
    "13": Asserted("test_errors.py::test_the_counts_readme_states", "13"),
    "5.47e11": Asserted(
        "test_resources.py::test_huge_enumeration_is_refused_before_writing", "5.47e+11"
    ),
    "1.6": Asserted("test_resources.py::test_huge_time_grid_is_refused", "1.6"),
    "4096": Input("SWEEP_CHUNK, designs per sweep chunk (dihw.vehicle.quarter_car.evaluate)"),
    "50": Asserted(
        "test_resources.py::test_default_budget_is_half_the_memory_at_most_what_is_free", "0.5"
    ),
    "24": Asserted(
        "test_resources.py::test_default_budget_is_half_the_memory_at_most_what_is_free", "24"
    ),
    "1.0": Asserted("test_resources.py::test_disc_mesh_estimate_bounds_the_actual_mesh", "1.0"),
    "20": Asserted("test_fuzz_design_files.py::test_the_budget_is_the_one_readme_states", "20"),
}

FLYWHEEL: dict[str, Entry] = {
    "100 000": Input("CSV_ROW_LIMIT, a constant of dihw.flywheel.enumeration_output"),
    "0.3308": Asserted(_RACK, "0.3308"),
    "88.4660": Asserted(_RACK, "88.4660"),
    "146": Asserted(_RACK, "0.146"),
    "20": Input("grid bound (d_i, d_p max/min 20 mm) of the study files"),
    "5": Input("grid bound (t min 5 mm) of the study files"),
    "6.0199": Asserted(
        "test_flywheel_transmission.py::test_inertance_and_damping_scale_with_ratio_squared",
        "6.0199",
    ),
    "0.3323": Asserted(_RACK, "0.3323"),
    "0.2218": Asserted(_RACK, "0.2218"),
    "0.5224": Asserted(_BALL, "0.5224"),
    "174.6249": Asserted(_BALL, "174.6249"),
    "123": Asserted(_BALL, "0.123"),
    "17": Asserted(_BALL, "0.017"),
    "2": Input("the ratio 2/d_p; lead 2 mm"),
    "5.9858": Asserted(_BALL, "5.9858"),
    "−0.2359": Asserted(_BALL, "0.2359"),
    "0.1573": Asserted(_BALL, "0.1573"),
    "52.24": Asserted(_BALL_PHYS, "52.24"),
    "87 312": Asserted(_BALL_PHYS, "87_312"),
    "6": Input("the inertance target, kg"),
    "29.5": Asserted(_BALL_PHYS, "29.5"),
    "58": Asserted(_BALL_PHYS, "58"),
    "0.57": Asserted(_BALL_PHYS, "0.57"),
    "145.879": Asserted(_REFINE, "145.879"),
    "0.221395": Asserted(_REFINE, "0.221395"),
    "123.083": Asserted(_REFINE, "123.083"),
    "0.156386": Asserted(_REFINE, "0.156386"),
    "1e-12": Asserted(_REFINE, "1e-12"),
    "0.146": Input("example disc outer diameter, m"),
    "0.020": Input("example bore and pinion diameter, m"),
    "0.005": Input("example disc thickness, m"),
    "100": Asserted("test_flywheel_transmission.py::test_ratios_are_the_study_formulas", "100.0"),
    "0.002": Input("example ball-screw lead, m"),
    "2.0": Input("example gear ratio"),
}

FEM: dict[str, Entry] = {
    "2": Input("2-D; tolerance 2 % (the ladder's stated tolerance)"),
    "1": Input("tolerance 1 % (the ladder's stated tolerance); Péclet 1"),
    "3": Input("tolerance 3 % on TEAM 30a loss and on the Agros mu_r and W_m"),
    "0.01": Input("case 1 speed range, 0.01x the peak-drag speed"),
    "10": Input("case 1 speed range, 10x the peak-drag speed"),
    "6.9e-4": Asserted(_FEM_VERIFY, "6.9e-4"),
    "4.2e-4": Asserted(_FEM_VERIFY, "4.2e-4"),
    "0.5": Input("tolerance 0.5 % between Maxwell stress and Lorentz, and on the Agros |B|"),
    "0.59": Asserted(_FEM_VERIFY, "0.59"),
    "1.5e-3": Asserted(_FEM_VERIFY, "1.5e-3"),
    "3.3e-7": Asserted(_FEM_VERIFY, "3.3e-7"),
    "1e-6": Input("tolerance between the velocity and time-harmonic forms"),
    "0": Input("TEAM 30a speed range start, rad/s"),
    "1200": Input("TEAM 30a speed range end, rad/s"),
    "6.3e-4": Asserted(_FEM_VERIFY, "6.3e-4"),
    "7.3e-4": Asserted(_FEM_VERIFY, "7.3e-4"),
    "6.6e-5": Asserted(_FEM_VERIFY, "6.6e-5"),
    "7.2e-4": Asserted(_FEM_VERIFY, "7.2e-4"),
    "1.14e-2": Asserted(_FEM_VERIFY, "1.14e-2"),
    "41": Input("speeds in benchmarks/fem_torque_speed.py"),
}

_EDGE = "test_fem_edge3d.py::"
_TEAM7_TEST = _EDGE + "test_team7_bz_at_50_hz_matches_measurement_on_a_coarse_mesh"
_SPHERE = _EDGE + "test_sphere_in_uniform_ac_field_matches_closed_form"
_TEAM7_FINE = "the h = 10 mm plate mesh, one run (README: approximate, not pinned)"
#: the TEAM 7 table: README's per cent are the benchmark's fractions (5.7 % is 0.057)
FEM_EDGE3D: dict[str, Entry] = {
    "17": Asserted(_SPHERE, "0.17"),
    "1e-9": Asserted(_SPHERE, "1e-9"),
    "7": Input("TEAM Problem 7"),
    "9": Input("COMPEL volume 9"),
    "3": Input("COMPEL 9(3), the issue"),
    "137": Input("first page of the cited paper"),
    "154": Input("last page of the cited paper"),
    "1990": Input("the cited paper's year"),
    "30": Input("plate mesh size h = 30 mm"),
    "15": Input("plate mesh size h = 15 mm"),
    "10": Input("plate mesh size h = 10 mm (the top-face 10–16 % is measured once)"),
    "50": Input("50 Hz, a TEAM 7 frequency"),
    "200": Input("200 Hz, a TEAM 7 frequency"),
    "0": Input("ωt = 0; z = 0"),
    "90": Input("ωt = 90°"),
    "19": Input("z = 19 mm, the plate's top face"),
    "7 347": Bench("team7.py", "7 347"),
    "20 989": Bench("team7.py", "20 989"),
    "5.7": Bench("team7.py", "0.057"),
    "10.1": Bench("team7.py", "0.101"),
    "4.2": Bench("team7.py", "0.042"),
    "7.9": Bench("team7.py", "0.079"),
    "5.6": Bench("team7.py", "0.056"),
    "10.9": Bench("team7.py", "0.109"),
    "10.3": Bench("team7.py", "0.103"),
    "17.8": Bench("team7.py", "0.178"),
    "3.6": Bench("team7.py", "0.036"),
    "6.0": Bench("team7.py", "0.060"),
    "2.0": Bench("team7.py", "0.020"),
    "3.8": Bench("team7.py", "0.038"),
    "2.8": Bench("team7.py", "0.028"),
    "5.0": Bench("team7.py", "0.050"),
    "9.8": Bench("team7.py", "0.098"),
    "6.5": Asserted(_TEAM7_TEST, "0.065"),
    "11": Asserted(_TEAM7_TEST, "0.11"),
    "5": Asserted(_TEAM7_TEST, "0.05"),
    "49 788": Approx("unknowns of " + _TEAM7_FINE),
    "2.4": Approx("Bz RMS at ωt = 0 on " + _TEAM7_FINE),
    "1.4": Approx("Bz RMS at ωt = 90° on " + _TEAM7_FINE),
    "14": Bench("team7.py", "0.14"),  # Jy RMS, least
    "62": Bench("team7.py", "0.62"),  # Jy RMS, largest
    "16": Approx("top-face Jy against the A4–B4 table, measured once"),
}

# The eddy section, one dict per part, so each part's owner edits only theirs.
_ONE_RUN = "one run, README marks it approximate"

EDDY_MODEL: dict[str, Entry] = {
    "2": Input("2-D / 2 mm (footprint margins) / 2 workers / 2p"),
    "3": Input("quasi-3-D, 3-D: model names; choice (3); L/R 3 ms; 3× the peak"),
    "1": Input("choice (1); order 1; 1 m/s"),
    # the calibration history (the values the earlier choices gave were measured then)
    "45": Input("the first footprint, 45 mm x 45°"),
    "6061": Input("the alloy's name"),
    "0.026": Approx("c_rot of the first choice, measured then"),
    "57": Approx("0.026 against 0.0464, measured then"),
    "60": Input("arc of the second choice, deg; like-pole ... 60° (also 600 rad/s elsewhere)"),
    "0.0347": Approx("plateau of the second choice, measured then"),
    "3.8e7": Input("Al-Maxwell conductivity, S/m (AEDT library)"),
    "1.23": Input("NdFe35 remanence, T; the rod's apparent-permeability gain (one run)"),
    "40": Input("the chosen arc, deg"),
    "0.0464": Asserted(_RP, "0.04642"),  # the published value, reached to 0.04642
    "2.49e7": Input("6061-T6 conductivity, S/m"),
    "75": Approx("the best 6061 footprint's share of the published value, measured then"),
    "0.0482": Approx("c_rot at a 50° arc, measured then"),
    "0.0490": Approx("c_rot at a 60° arc, measured then"),
    "50": Input("arc 50°; 50 turns (the old coil base)"),
    "0.0243": Asserted(_BS, "0.0243"),
    "0.0232": Input("the published ball-screw c_rot"),
    "4.7": Asserted(_BS, "4.7"),  # also the 3-D model's +4.7 % (0.0486 against 0.0464)
    "0.990": Asserted(_RP, "0.990"),
    "0.995": Asserted(_BS, "0.995"),
    "0.9735": Input("the study's published R² (rack and pinion)"),
    "0.9851": Input("the study's published R² (ball screw)"),
    "0": Input("0–100 rad/s fit range; 0 A; 0 (complete ring, exactly)"),
    "100": Input("0–100 rad/s fit range; 100 A-turns; L/R 100 ms"),
    "0.1": Input("the study's quoted 0.1 m/s"),
    "0.0318": Asserted(_CONVERSIONS, "0.0318"),
}

#: the magnet study's table (the default q3d model): rack-and-pinion columns from the study test
#: (it runs the whole study), ball-screw columns from benchmarks/eddy_section_study.py; the
#: section model's ratios the text compares them with, as they were measured before issue 11
_RP_COLUMNS = (
    "0.04854 1.000 485.4 0.0314 0.0213 0.0148 0.0105 0.648 0.438 0.304 0.216 314 213 148 105 "
    "0.001944 0.040 19.4 0.01216 0.251 121.6 0.0360 0.743 360 0.0199 0.0730 0.0918 0.409 1.503 "
    "1.891 199 730 918 0.0973 0.186 2.005 3.823 973 1855 0.04151 0.855 415.1"
).split()
_BS_COLUMNS = (
    "0.02513 2.48e5 0.0156 0.0101 0.0067 0.0046 0.619 0.400 0.267 0.181 1.53e5 9.9e4 6.6e4 "
    "4.5e4 0.00114 0.045 1.13e4 0.006294 0.250 6.21e4 0.01866 1.84e5 0.0107 0.0366 0.0449 "
    "0.426 1.456 1.785 1.06e5 3.61e5 4.43e5 0.0504 0.0942 3.749 5.0e5 9.3e5 0.0220 0.876 2.17e5"
).split()
EDDY_MAGNET_STUDY: dict[str, Entry] = (
    {n: Asserted(_RP_STUDY, n) for n in _RP_COLUMNS}
    | {n: Bench(_BS_STUDY, n) for n in _BS_COLUMNS if n not in _RP_COLUMNS}
    | {
        n: Approx("a rack-and-pinion ratio, " + _THEN)
        for n in "0.646 0.213 3.887 0.042 0.829".split()
    }
    | {
        # 0.250 is also a coil-study row (one run), 0.047 the section model's ball-screw like poles
        "0.047": Bench(_BS_STUDY, "0.047"),
        "3.4": Asserted(_DEFAULT, "3.4"),  # q3d ball-screw base above the section model's
        "4.0": Asserted(_RP_STUDY, "0.040"),  # like poles with q3d, % of the base
        "4": Input("gap 4 mm; 4 segments; 4 A"),
        "6": Input("gap 6 mm; ≈ 6 N·s/m (approximate); 6 A/mm²"),
        "8": Input("gap 8 mm; κ_max g = 8"),
        "10": Input("gap 10 mm; 10 A/mm²; 10 W/m²K"),
        "5": Input("height 5 mm; 5 s"),
        "15": Input("height 15 mm; 15 cases"),
        "20": Input("height 20 mm; 20 mm core; 20 m/s; 20-speed curve"),
        "38": Approx("the section model's ball-screw study wall time, s, measured once"),
    }
)

#: the default (q3d) model on the calibrated bases, not re-chosen
EDDY_DEFAULT_MODEL: dict[str, Entry] = {
    "0.0485": Asserted(_DEFAULT, "0.0485"),
    "485": Asserted(_DEFAULT, "485"),
    # also the coil car's 4.6 Wh/km on the step (one run)
    "4.6": Asserted(_DEFAULT, "4.6"),
    "7.89": Asserted(_DEFAULT, "7.89"),
    "0.0251": Asserted(_DEFAULT, "0.0251"),
    "8.3": Asserted(_DEFAULT, "8.3"),
    "4.89": Asserted(_DEFAULT, "4.89"),
    "484": Asserted(_MAIN_JOB, "484"),
    "461": Approx("the main-job example's c_trans with " + _THEN),
}

EDDY_COILS_UNWOUND: dict[str, Entry] = {
    # the wound base's L/R, 12 ms (also the old core footprint's inner radius, 12 mm)
    "12": Asserted(_WOUND, "0.01197"),
    "71": Input("core footprint r 12–71 mm"),
    "300": Input(
        "a target damping, N·s/m; the speed of the coil's inductance and core flux, rad/s"
    ),
    "0.71": Input("the wire, mm"),
    "200": Input("200 A-turns at 4 A (50 turns x 4 A); 200 V; 200-turn C-core; ≤ 200"),
    "0.016": Approx("c_trans at 1 A, " + _ONE_RUN),
    "0.065": Approx("c_trans at 2 A, " + _ONE_RUN),
    "0.147": Approx("c_trans at 3 A, " + _ONE_RUN),
    "0.262": Approx("c_trans at 4 A, " + _ONE_RUN),
    "9800": Input("B_r h/μ0 of a 10 mm NdFeB magnet, A (arithmetic)"),
    "34": Approx("6800 / 200 A-turns; 34 layers (wound base)"),
    "0.035": Approx("like coils / base, " + _ONE_RUN),
    "0.52": Approx("pole piece / base, " + _ONE_RUN),
    "0.26": Approx("single pole / base, " + _ONE_RUN),
    "2.04": Approx("2 segments / base, " + _ONE_RUN),
    "3.83": Approx("4 segments / base, " + _ONE_RUN),
    "117": Approx("one-sided magnet c_trans, " + _ONE_RUN),
    "136": Approx("with the unpowered core, " + _ONE_RUN + "; 136 °C (wound base)"),
    "1.47": Approx("the 2-D section's gain, " + _ONE_RUN),
    "142": Approx("at 4 A, " + _ONE_RUN),
    "420": Approx("magnet pair + coils at 0 A, " + _ONE_RUN),
    "412": Approx("at 4 A, " + _ONE_RUN),
    "80": Input("SATURATION_WARNING_FRACTION, % of B_sat"),
    "14": Input("cases in the coil studies"),
}

EDDY_NONLINEAR: dict[str, Entry] = {
    "1010": Input("steel grade"),
    "1018": Input("steel grade"),
    "19": Input("M-19, the silicon iron's grade"),
    "1e-10": Asserted("test_fem_nonlinear.py::test_linear_bh_equals_the_linear_solver", "1e-10"),
    "1e-9": Asserted("test_fem_nonlinear.py::test_moving_plate_linear_bh_and_saturation", "1e-9"),
    "53": Approx("r_{k+1}/r_k², measured once"),
    "8e-4": Approx("residual, measured once"),
    "4e-13": Approx("residual, measured once"),
    "20 000": Input("A-turns of the Newton and C-core cases"),
    # also Lubin 2015 "within 0.3 %" (benchmarks/README.md, eddy_lubin2015.py: 0.0030; the test
    # asserts 2 %) under the same key
    "0.3": Asserted("test_fem_nonlinear.py::test_ccore_against_ampere_circuit", "0.003"),
    "1.2": Asserted("test_fem_nonlinear.py::test_ccore_against_ampere_circuit", "0.012"),
    # C-core below the circuit at 5000 A-turns (asserted < 4.5 %); like coils / coil base
    # like coils / coil base and the C-core at 5000 A-turns (measured once); a q3d family time
    "3.6": Bench("eddy_3d_curve.py", "3.6 (0.6)"),
    "6.6": Approx("C-core below the circuit at 20 000 A-turns, measured once (asserted < 7.5 %)"),
    "5000": Input("A-turns of a C-core case"),
    "4.5": Asserted("test_fem_nonlinear.py::test_ccore_against_ampere_circuit", "0.045"),
    "7.5": Asserted("test_fem_nonlinear.py::test_ccore_against_ampere_circuit", "0.075"),
    "3e-7": Bench("fem_nonlinear_getdp.py", "3e-7"),
    "0.7": Bench("fem_nonlinear_newton.py", "0.70"),
    "2.7": Bench("fem_nonlinear_newton.py", "2.72"),
    "13": Input("TEAM problem 13 (searched)"),
    "24": Input("TEAM problem 24 (searched)"),
    # the published non-linear case (Agros2D's planar electromagnet test); TEAM 25 not built
    "25": Input("TEAM problem 25 (searched, not buildable from text)"),
    "5e-6": Asserted(
        "test_fem_agros_electromagnet.py::"
        "test_curve_is_the_monotone_cubic_mu_r_table_the_reference_samples",
        "5e-6",
    ),
    "5e-3": Asserted(_AGROS, "0.005"),
    "3e-2": Asserted(_AGROS, "0.03"),
    "0.9999": Bench("fem_agros_electromagnet.py", "0.9999"),
    "1.0007": Bench("fem_agros_electromagnet.py", "1.0007"),
    "1.0114": Bench("fem_agros_electromagnet.py", "1.0114"),
    "1.0002": Bench("fem_agros_electromagnet.py", "1.0002"),
    "0.9974": Bench("fem_agros_electromagnet.py", "0.9974"),
    "1.0147": Bench("fem_agros_electromagnet.py", "1.0147"),
    "1.5e-2": Bench("fem_agros_electromagnet.py", "1.5 %"),
    "7": Bench("fem_agros_electromagnet.py", "7"),
    "1.12": Bench("fem_agros_electromagnet.py", "1.12"),
    "3.5": Input("plate element size 3.5 mm (the coarse-plate row)"),
    "0.9991": Bench("fem_agros_electromagnet.py", "0.9991"),
    "2.07": Bench("fem_agros_electromagnet.py", "2.07"),
}

_WIRES = "test_eddy_coil_winding.py::test_wire_table_against_its_cited_sources"
_ENDS = "test_eddy_coil_end_turns.py::"
EDDY_COIL_DESIGN: dict[str, Entry] = {
    "60317": Input("IEC 60317, the wire standard"),
    "0.00393": Asserted("test_eddy_coil_winding.py::test_temperature_coefficient", "0.00393"),
    "90": Input("the warning fraction of a limit, %"),
    "180.902": Asserted("test_eddy_coil_winding.py::test_turns_and_resistance_by_hand", "0.180902"),
    "0.393886": Asserted(
        "test_eddy_coil_winding.py::test_turns_and_resistance_by_hand", "0.393886"
    ),
    "6.0": Approx("FEM over the gap formula on the test mesh, measured once (asserted < 10 %)"),
    # the wound base (designs/eddy_coil_winding_base.toml, chosen in benchmarks/eddy_coil_base.py)
    "30": Input("window 30 x 30 mm; 30 ms"),
    "28": Input("the chosen window build, mm"),
    "62": Input("the chosen window height, mm; the 62 mm core"),
    "78": Input("turns per layer of the chosen window (34 x 78 = 2652)"),
    "2652": Asserted(_WOUND, "2652"),
    "5304": Asserted(
        "test_eddy_coil_study.py::test_base_gives_the_study_value_it_was_chosen_for", "5304.0"
    ),
    "4.24e-3": Bench("eddy_coil_base.py", "4.24e-3"),
    "0.01432": Bench("eddy_coil_base.py", "0.01432"),
    "0.0142": Input("the study's coil value at 2 A, N·m·s/rad"),
    "175": Approx("W per coil and V of the two in series, " + _ONE_RUN),
    "43.8": Approx("Ω hot per coil, " + _ONE_RUN),
    "1.05": Approx("L at rest, H, " + _ONE_RUN),
    "0.57": Approx("L at 300 rad/s, H, " + _ONE_RUN),
    "155": Input("the temperature limit, °C"),
    # B–H against linear and ferrite's B–H effect, % (one run); also q3d family CPU time, pole arc
    "0.4": Bench("eddy_3d_curve.py", "0.4"),
    "0.8": Bench("eddy_3d_curve.py", "0.8"),
    # the wire table checked against its cited sources (issue 12)
    "0.100": Asserted(_WIRES, "0.100"),
    "0.500": Asserted(_WIRES, "0.500"),
    "0.56": Asserted(_WIRES, "0.560"),
    "2.00": Asserted(_WIRES, "2.000"),
    "2.000": Asserted(_WIRES, "2.000"),
    "2.112": Asserted(_WIRES, "2.112"),
    "2.114": Asserted(_WIRES, "2.114e-3"),
    # end turns: the air-cored winding's 3-D against 2-D inductance
    "1e-8": Asserted(_ENDS + "test_loop_mutual_inductance_equals_biot_savart_flux", "1e-8"),
    "1e-4": Asserted(_ENDS + "test_thin_wire_rectangle_is_grovers_closed_form", "1e-4"),
    "1.709": Asserted(_ENDS + "test_long_coil_limit_and_the_base_winding", "1.709"),
    "0.261": Asserted(_WOUND, "0.2609"),
}

#: every other coil row, predicted: one run of the coil study (README says so)
EDDY_COIL_ROWS: dict[str, Entry] = {
    n: Approx("coil study row, " + _ONE_RUN)
    for n in (
        "0.01089 0.936 0.76 0.0109 127 0.00358 0.0322 0.0573 2.250 4.001 0.00272 "
        "0.0245 0.0436 0.38 1.14 1.51 0.06 7.6 10.1 0.55 1e-36 0.00779 0.544 0.00594 0.48 "
        "0.00365 0.255 0.00304 0.40 0.02387 1.667 0.01952 0.51 261 350 0.01211 0.01424 0.846 "
        "0.00903 0.01083 0.54 −15 0.03892 2.718 0.03209 0.70 0.0117 23 0.279 1.79 2.947"
    ).split()
}

_LAG = "vehicle_coil_lag.py"
EDDY_COIL_CAR: dict[str, Entry] = {
    "1e-12": Asserted(
        "test_eddy_coil_driver.py::test_voltage_limited_step_is_exactly_first_order_at_l_over_r",
        "1e-12",
    ),
    "900": Input("the skyhook's c_min, N·s/m"),
    "1500": Input("the skyhook's c_max and the car's damper, N·s/m"),
    "600": Input("the coil's variable part, N·s/m; 600 rad/s"),
    "87.6": Input("the coil's hot resistance in the benchmark, Ω (the wound base's)"),
    "0.05": Bench(_LAG, "+0.05 %"),
    "0.29": Bench(_LAG, "+0.29 %"),
    "1.9": Bench(_LAG, "+1.93 %"),
    "10.2": Bench(_LAG, "+10.23 %"),
    "4.3": Bench(_LAG, "+4.29 %"),
    "10.0": Bench(_LAG, "+9.96 %"),
    "2.8": Bench(_LAG, "2.8 Wh/km"),
    "1.3": Bench(_LAG, "1.3 Wh/km"),
    "0.973": Bench(_LAG, "0.973"),
    "0.656": Bench(_LAG, "0.656"),
    "0.303": Bench(_LAG, "0.303"),
    "0.25": Input("strut speed, m/s"),
    "1.94": Bench(_LAG, "+1.94 %"),
    "0.5": Bench(_LAG, "0.5 m/s"),  # also the 3-D check's 0.5 % (asserted 0.005)
    "26.0": Approx("the coil project's c_trans at 1 A, " + _ONE_RUN),
    "104.0": Approx("at 2 A, " + _ONE_RUN),
    "104": Approx("at 2 A, " + _ONE_RUN),
    "1.048": Approx("L of the coil table, H, " + _ONE_RUN),
    "0.16": Approx("lag penalty on ISO A, " + _ONE_RUN),
    "2.5": Approx("Wh/km on ISO A, " + _ONE_RUN),
    "0.0457": Asserted(
        "test_vehicle_coil_compiled.py::test_saturating_inductance_step_converges_to_the_ode_solution",
        "0.0457",
    ),
    "129": Input("INDUCTANCE_SAMPLES: currents at which the compiled engine samples an L(i)"),
    "1.049": Approx("L(i) of the coil project's lag penalty at 1-2 A, H, " + _ONE_RUN),
    "132": Bench("vehicle_engine.py", "132 sims/s"),
    "0.21": Bench("vehicle_engine.py", "0.21 sims/s"),
}

_LOWRM = "eddy_lowrm3d.py"
EDDY_LOWRM3D: dict[str, Entry] = {
    "1e-6": Asserted(
        "test_eddy_lowrm3d.py::test_mesh_convergence_and_comparison_opposite_poles", "1e-6"
    ),
    "0.05223": Bench(_LOWRM, "0.052227"),
    "0.05229": Bench(_LOWRM, "0.0522943"),
    "1.0013": Bench(_LOWRM, "1.0013"),
    "0.02642": Bench(_LOWRM, "0.0264193"),
    "0.02646": Bench(_LOWRM, "0.0264598"),
    "1.0015": Bench(_LOWRM, "1.0015"),
    "0.01306": Bench(_LOWRM, "0.0130567"),
    "0.01356": Bench(_LOWRM, "0.0135574"),
    "1.038": Bench(_LOWRM, "1.0383"),
    "0.00193": Bench(_LOWRM, "0.00193565"),
    "3.7": Bench(_LOWRM, "3.7 %"),
    "1.5": Input("the like-pole slope's stated uncertainty, %"),
    "0.28": Bench("eddy_like_poles_mesh.py", "0.00193565"),  # normal / Richardson 0.0019303
    "0.08": Bench("eddy_like_poles_mesh.py", "0.00193186"),  # fine / Richardson
    # like poles 4.2 % of the base (also FEMM 4.2, the library's version, in the B–H part)
    "4.2": Asserted(
        "test_eddy_like_poles.py::test_like_over_opposite_is_a_small_fraction", "0.0418"
    ),
    "6.7": Approx("the earlier opposite-pole assumption, measured then"),
}

_CURVE3D = "eddy_3d_curve.py"
EDDY_3D: dict[str, Entry] = {
    "2e-5": Asserted("test_eddy_fourier3d.py::test_field_is_the_exact_block_field", "2e-5"),
    "5e-4": Approx("harmonic truncation, coarse, measured once"),
    "3e-6": Approx("harmonic truncation, normal, measured once"),
    "2e-10": Approx("harmonic truncation, fine, measured once"),
    "1e-3": Asserted("test_eddy_fourier3d.py::test_harmonic_convergence_is_exponential", "1e-3"),
    "1e-5": Asserted("test_eddy_fourier3d.py::test_harmonic_convergence_is_exponential", "1e-5"),
    "18": Approx("the circle's slope miss, approximately"),
    "0.0486": Asserted(_3D, "0.0486"),
    "0.9965": Asserted(_3D, "0.9965"),
    "7.90": Asserted(_3D, "7.90"),
    "315": Asserted(_3D, "315.0"),
    "5.96": Asserted(_RP, "5.96"),
    "231": Asserted(_RP, "231"),
    "0.80": Bench(_CURVE3D, "0.797"),
    "221": Bench(_CURVE3D, "221.1"),
    "0.72": Bench(_CURVE3D, "0.720"),
    "316": Bench(_CURVE3D, "315.8"),
    "0.61": Bench(_CURVE3D, "0.609"),
    "11": Input("issue 11"),
    "1.7": Input("the published axial-flux comparison issue 11 quotes"),
    "1.4": Input("the published axial-flux comparison issue 11 quotes"),
    "10.5": Bench(_CURVE3D, "10.5 s"),
    "12.0": Bench(_CURVE3D, "12.0 s"),
    # also q3d's largest slope error, 0.27 % (eddy_3d_curve.py part 3: -2.7e-03)
    "0.27": Asserted(_RP, "0.27"),
    "3.63": Asserted(_BS, "3.63"),
    "278": Asserted(_BS, "278"),
    "0.0252": Asserted(_BS, "0.0252"),
    "4.90": Asserted(_BS, "4.90"),
    "387": Asserted(_BS, "387"),
    "0.24": Asserted(_BS, "0.24"),
    "16": Input("2p = 16 poles"),
    "0.43": Bench(_CURVE3D, "0.432"),
    "0.92": Bench(_CURVE3D, "0.917"),
    "0.85": Bench(_CURVE3D, "0.846"),
    "7e-14": Approx("dihw eddy verify, measured once"),
    "5e-16": Approx("dihw eddy verify, measured once"),
    "1.0": Bench(
        _CURVE3D, "1.0"
    ),  # a family pole arc; also dihw eddy verify's order (measured once)
    "2.8e-4": Approx("dihw eddy verify, measured once"),
    "1.4e-6": Approx("dihw eddy verify, measured once"),
    "0.15": Approx("dihw eddy verify, measured once"),
    "−360": Input("the default Halbach magnetisation angle step, −360°·i/n"),
}

#: q3d against the 3-D reference on the family (benchmarks/eddy_3d_curve.py --fast, part 3)
EDDY_Q3D: dict[str, Entry] = {
    n: Bench(_CURVE3D, n)
    for n in (
        "2.0 309 2.0e-03 -1.4e-03 5.9 18.5 399 2.2e-03 -1.5e-03 1.6 32.3 4.5e-04 3.6e-06 58.5 "
        "4.6e-04 -1.5e-04 35.4 238 1.0e-03 -7.3e-04 27.8 3.7e-03 -2.7e-03 20.4 3.0 95.4 162 "
        "7.1e-04 -4.3e-04 11.4 94.7 6.2e-03 2.5e-05 4.8 3.9e-03 8.1e-04 210 1.1e-03 -9.5e-04 "
        "54.0 1.5e-03 -1.2e-03 11.9 58.7 6.2e-04 -5.2e-04 21.5 3.2 202.8 184 2.3e-03 -5.7e-04 "
        "2.3 11.1 0.2"
    ).split()
} | {
    "0.6": Bench(_CURVE3D, "0.6"),  # a pole arc
    "0.75": Bench(_CURVE3D, "0.75"),  # a pole arc
    "0.9": Bench(_CURVE3D, "0.9 (0.3)"),  # the least wall time; also Lubin's pole arc 0.9 (input)
    "0.62": Bench(_CURVE3D, "6.2e-3"),  # the largest q3d error, %
    "22": Bench(_CURVE3D, "21.5 s wall"),  # the largest wall time, 21.5 s, rounded up
    "390": Bench(_CURVE3D, "390.6"),  # the section's largest time on the family (part 2)
    "0.01": Input("the error bound error_vs_3d states for q3d"),
    "21": Input("speeds from 0 to 10x the 3-D peak"),
    "17": Input("load average 13–17"),
    "9": Input("designs of the table under 10 s wall (9 of 13), counted there"),
    "31": Input("the example project's 31-speed curve"),
    "2e-3": Approx("slope at refinement 0.5 against 1, measured once"),
    "1.6e-3": Approx("slope on the coarser field grid, measured once"),
}

_HALBACH = "test_eddy_halbach.py::test_example_curve_and_the_strong_side"
EDDY_HALBACH: dict[str, Entry] = {
    "1993": Input("a cited paper's year"),
    "1996": Input("a cited paper's year"),
    "32": Input("IEEE Trans. Ind. Appl. volume 32; 32 segments"),
    "4e-6": Approx("weak-side fundamental, measured once (asserted < 1e-3)"),
    "4e-4": Approx("weak-side third harmonic, measured once (asserted 1 %)"),
    "250": Input("a drag comparison speed, rad/s"),
    "500": Input("a drag comparison speed, rad/s; a mufem comparison speed, rpm"),
    "1.2e-4": Approx("section FEM against Fourier drag, measured once (asserted 1e-3)"),
    "3.5e-4": Approx("3-D field against magpylib, T, measured once (asserted 1e-3 T)"),
    "0.78": Approx("the largest field, T, measured once"),
    "0.8102": Asserted(_HALBACH, "0.8102"),
    "107.4": Asserted(_HALBACH, "107.4"),
    "246": Bench("eddy_halbach.py", "245.9"),
    "1.347": Asserted(_HALBACH, "1.347"),
    "0.1965": Asserted(_HALBACH, "0.1965"),
    "0.674": Bench("eddy_halbach.py", "0.674"),
    "0.5868": Bench("eddy_halbach.py", "0.5868"),
    "1.149": Bench("eddy_halbach.py", "1.149"),
    "0.5875": Bench("eddy_halbach.py", "0.5875"),
}

_LUBIN = "eddy_lubin2015.py"
EDDY_LUBIN: dict[str, Entry] = {
    "51": Input("IEEE Trans. Magn. volume 51"),
    "2015": Input("the cited paper's year"),
    "1.25": Input("the published B_r, T"),
    "5.7e7": Input("the published copper conductivity, S/m"),
    "1000": Input("the published back iron's μ_r; a mufem comparison speed, rpm"),
    "150": Input("the published curve's range, rpm"),
    "3000": Input("the published curve's range, rpm"),
    "2000": Input("a mufem comparison speed, rpm"),
    "27.72": Bench(_LUBIN, "27.72"),
    "972": Bench(_LUBIN, "971.6"),
    "27.76": Input("the published peak, N·m"),
    "975": Input("the published peak speed, rpm"),
    "−7.5": Bench(_LUBIN, "−7.5 %"),
    "1.1": Bench(_LUBIN, "+1.1 %"),
    "6.4": Bench(_LUBIN, "+6.4 %"),
}

RIG: dict[str, Entry] = {
    "95": Input("the 95 % interval (a definition)"),
    "26.31": Asserted(_SPRING, "26.31"),
    "0.44": Asserted(_SPRING, "0.44"),
    "27.07": Asserted(_SPRING, "27.07"),
    "6": Input("the noise-floor threshold, 6 σ"),
    "2": Input("2 combined standard errors; 2-million rows; the 2-DOF model"),
    "10": Input("the 10 % ζ-change threshold; the b recovery tolerance 10 % (asserted there)"),
    "0.99": Input("the R² threshold"),
    "0.01": Input("the runs-test p threshold"),
    "600": Input("the bootstrap's time limit, s"),
    "2000": Input("the long record's duration, s"),
    "1": Input("1 kHz sampling"),
    "3": Input("the double-trigger warning threshold, %"),
    "0": Input("a parameter at its bound is reported as 0"),
    "14": Input("half-cycles per window in the figure"),
}

_VEHICLE_ENGINE = "vehicle_engine.py"
_VEHICLE_FULLCAR = "vehicle_fullcar.py"
VEHICLE: dict[str, Entry] = {
    "5": Input("the study's cases 5–7; DP5; b = 5 kg; 0–5 s; the 5 % tyre-load bound"),
    "7": Input("the study's cases 5–7; the 7-DOF full car"),
    "8608": Input("ISO 8608, the standard"),
    "4": Input("G_A = 4×10⁻⁶ m³ (the study's); four corners"),
    "10": Input("10⁻⁶ (exponent); the 10-DOF handling model"),
    "1": Input("1 ms step"),
    "0": Input("b = 0; t = 0; 0–5 s"),
    "2.0046": Asserted(_STEP + "test_passive_b0_all_published_metrics", "2.0046"),
    "1163.1": Asserted(_STEP + "test_passive_b0_all_published_metrics", "1163.1"),
    "1164.2": Input("published tyre load, N"),
    "0.1180": Asserted(_STEP + "test_passive_b0_all_published_metrics", "0.1180"),
    "0.3417": Asserted(_STEP + "test_passive_b0_all_published_metrics", "0.3417"),
    "0.3418": Input("published peak time, s"),
    "53.7161": Asserted(_STEP + "test_passive_b0_all_published_metrics", "53.7161"),
    "2.0306": Asserted(_STEP + "test_passive_b0_all_published_metrics", "2.0306"),
    "6": Input("b = 6 kg"),
    "1.9632": Asserted(_STEP + "test_passive_b6", "1.9632"),
    "1.9633": Input("published, m/s²"),
    "900": Input("the skyhook's c_min, N·s/m"),
    "1500": Input("the skyhook's c_max, N·s/m"),
    "1.7161": Asserted(_STEP + "test_controlled_published_acceleration", "1.7161"),
    "1.7176": Input("published, m/s²"),
    "1.6605": Asserted(_STEP + "test_controlled_published_acceleration", "1.6605"),
    "1.6610": Input("published, m/s²"),
    "1.6746": Asserted(_STEP + "test_controlled_published_acceleration", "1.6746"),
    "1.6748": Input("published, m/s²"),
    "14": Input("b_on = 14 kg"),
    "1.7621": Asserted(_STEP + "test_controlled_published_acceleration", "1.7621"),
    "1.7616": Input("published, m/s²"),
    "94 497.5": Asserted("test_vehicle_exact.py::test_critical_stiffness_value", "94497.5"),
    "1987": Input("the tyre model's year"),
    "−2": Asserted(_GEAR, "-2.0"),
    "−16": Asserted(_GEAR, "-16.0"),
    "1e-5": Asserted(_GEAR, "1e-5"),
    "1e-9": Asserted("test_vehicle_compiled.py::_compare", "1e-9"),
    "2": Input("the 2-core machine"),
    "5 000": Input("the issue's aim, simulations/s"),
    # of vehicle_engine.py, load 1.7-2.1, and the same-process comparison with the kernel before)
    "3.0": Bench(_VEHICLE_ENGINE, "3.0 ms"),  # one simulation with histories
    # the compiled full car, batch of 128 (benchmarks/vehicle_fullcar.py, vectorised kernel)
    "128": Bench(_VEHICLE_FULLCAR, "batch of 128"),
    "500": Input("the issue's aim for the full car, simulations/s"),
    "15": Input("the issue's aim for the main job cold, s"),
    # re-measured with all of issue 14 merged, on the idle machine (the host's fast phase)
    "1 000": Input("designs in the threaded batch"),
    # the sixth session: one law's own kernel (benchmarks/README, "One law's own kernel")
    "512": Input("compiled.SINGLE_LAW_FROM, designs"),
    "1.06": Bench(_VEHICLE_ENGINE, "0.473 → 0.445 (1.06×)"),
    "1.23": Bench(_VEHICLE_ENGINE, "1.06–1.23×"),
    "6 675": Bench(_VEHICLE_ENGINE, "passive linear 6 675–7 498"),  # five calls each
    "7 498": Bench(_VEHICLE_ENGINE, "passive linear 6 675–7 498"),
    "6 135": Bench(_VEHICLE_ENGINE, "passive with a table\n  6 135–6 269"),
    "6 269": Bench(_VEHICLE_ENGINE, "6 135–6 269 sims/s"),
    "5 433": Bench(_VEHICLE_ENGINE, "a table 5 433–5 920"),
    "5 920": Bench(_VEHICLE_ENGINE, "a table 5 433–5 920"),
    "52": Bench(_VEHICLE_ENGINE, "74, 84 and 52 of the 136"),
    "74": Bench(_VEHICLE_ENGINE, "74, 84 and 52 of the 136"),
    "84": Bench(_VEHICLE_ENGINE, "74, 84 and 52 of the 136"),
    "5 018": Bench(_VEHICLE_ENGINE, "parallel 5 018–6 663 sims/s"),
    "6 663": Bench(_VEHICLE_ENGINE, "parallel 5 018–6 663 sims/s"),
    "3 008": Bench(_VEHICLE_ENGINE, "inertial node 3 008–4 150"),
    "4 798": Bench(_VEHICLE_ENGINE, "first-order node 3 288–4 798"),
    "3.1": Bench(_VEHICLE_ENGINE, "3.0 and 3.1 s for a"),  # first call, fastest phase
    "4.1": Bench(_VEHICLE_ENGINE, "4.1 and 4.2 s under"),
    "4.2": Bench(_VEHICLE_ENGINE, "4.1 and 4.2 s under"),
    "785": Bench(_VEHICLE_FULLCAR, "785–1 162 in all"),  # the fast phase, batch of 128
    "1 162": Bench(_VEHICLE_FULLCAR, "785–1 162 in all"),
    "582": Bench(_VEHICLE_FULLCAR, "582–693 in all"),
    "693": Bench(_VEHICLE_FULLCAR, "582–693 in all"),
    "10.4": Bench("pipeline_example.py", "10.7 and 10.4 s wall"),  # main job cold, fast
    "17.0": Bench("pipeline_example.py", "17.0 and 15.7 s in one process"),
    "4.3": Bench(_VEHICLE_ENGINE, "4.3 s (4.6 s CPU) / 4.5 s"),
    "4.5": Bench(_VEHICLE_ENGINE, "4.3 s (4.6 s CPU) / 4.5 s"),
    # README's main job cold, the fast phase
    "11.5": Bench("pipeline_example.py", "10.98 s and 11.50 s wall"),
    "9.7": Bench("pipeline_example.py", "| best of 3 | 9.7 s | 15.1 s | 1.55× |"),
    "10.3": Bench("pipeline_example.py", "| 2 | 10.3 s, 15.8 s CPU"),
    "15.1": Bench("pipeline_example.py", "| best of 3 | 9.7 s | 15.1 s | 1.55× |"),
    # the fifth session: shorter stages, every law on every layout, the host's two phases
    "0.4": Input("the CPU time per simulation at which two cores give 5 000/s, ms"),
    "0.70": Bench(_VEHICLE_ENGINE, "0.70–0.75"),  # A/B ratios against the kernel before
    "0.97": Bench(_VEHICLE_ENGINE, "0.96–0.97"),
    "1.02": Bench(_VEHICLE_ENGINE, "1.02–1.03×"),  # the two noisy rows
    "1.03": Bench(_VEHICLE_ENGINE, "1.02–1.03×"),
    "2.1": Bench(_VEHICLE_ENGINE, "2.1–9.6×"),  # variant kernels against the general one
    "9.6": Bench(_VEHICLE_ENGINE, "2.1–9.6×"),
    "133": Bench(_VEHICLE_ENGINE, "133 of 136"),
    "136": Bench(_VEHICLE_ENGINE, "136 combinations"),
    "5.3": Bench(_VEHICLE_ENGINE, "5.3 s for a passive car and 5.7 s"),  # first call, slow
    "5.7": Bench(_VEHICLE_ENGINE, "5.3 s for a passive car and 5.7 s"),
    "663": Bench(_VEHICLE_FULLCAR, "678, 695, 663"),  # metrics only, batch of 128
    "695": Bench(_VEHICLE_FULLCAR, "678, 695, 663"),
    "609": Bench(_VEHICLE_FULLCAR, "663, 622, 609"),
    "473": Bench(_VEHICLE_FULLCAR, "473, 537, 579"),
    "579": Bench(_VEHICLE_FULLCAR, "473, 537, 579"),
    "8": Bench(_VEHICLE_FULLCAR, "8 calls of 9"),
    "9": Bench(_VEHICLE_FULLCAR, "8 calls of 9"),
    "412": Bench(_VEHICLE_FULLCAR, "431, 429, 412"),  # the histories batch, same run
    "633": Bench(_VEHICLE_FULLCAR, "571, 583, 633"),
    "13.8": Bench("pipeline_example.py", "15.3, 13.8 and 16.6 s"),  # main job cold, slow
    "18.2": Bench("pipeline_example.py", "18.2, 17.4, 15.2, 17.0 s"),
    "0.5": Approx("full car against the exact delayed answer, measured once (asserted < 3 %)"),
    "3": Asserted(
        "test_vehicle_fullcar_roads.py::test_random_road_rms_matches_the_exact_delayed_two_track_answer",
        "0.03",
    ),
    "1.6": Approx("tyre load against the exact answer, measured once (asserted < 5 %)"),
    "1e-10": Asserted(
        "test_vehicle_fullcar_curve.py::test_linear_table_is_the_extra_linear_damper_at_its_corner",
        "1e-10",
    ),
}


def _merged(*parts: dict[str, Entry]) -> dict[str, Entry]:
    """One section's registry from its parts; a number registered twice is an error."""
    out: dict[str, Entry] = {}
    for part in parts:
        twice = sorted(out.keys() & part.keys())
        assert not twice, f"registered in two parts of one section (keep one entry): {twice}"
        out |= part
    return out


#: README section (start of the heading after "## ") -> its registry
REGISTRY: dict[str, dict[str, Entry]] = {
    "Set-up": SETUP,
    "The main job": MAIN_JOB,
    "Other capabilities": OTHER_COMMANDS,
    "Reliability": RELIABILITY,
    "Layout": {},
    "Documentation and examples": {},
    "Flywheel inerters": FLYWHEEL,
    "2-D eddy-current FEM": FEM,
    "3-D eddy-current FEM on edge elements": FEM_EDGE3D,
    "Eddy-current dampers": _merged(
        EDDY_MODEL,
        EDDY_DEFAULT_MODEL,
        EDDY_MAGNET_STUDY,
        EDDY_COILS_UNWOUND,
        EDDY_NONLINEAR,
        EDDY_COIL_DESIGN,
        EDDY_COIL_ROWS,
        EDDY_COIL_CAR,
        EDDY_LOWRM3D,
        EDDY_3D,
        EDDY_Q3D,
        EDDY_HALBACH,
        EDDY_LUBIN,
    ),
    "Rig identification": RIG,
    "Vehicle simulation": VEHICLE,
}


_NUMBER = re.compile(r"(?<![\w.])[−-]?\d+(?:[ ,]\d{3})*(?:\.\d+)?(?:e-?\d+)?(?!\w)")
_PATH_OR_NAME = re.compile(r"`[^`]*`")  # code spans: file names, commands, identifiers
#: "about 65 s", "≈ 9800 A", "~8 s", "about 5–10 s", "about 0.1 / 0.2 %": the numbers right
#: after the marker (and the rest of a range or a slash list) are marked approximate.
_APPROX_MARK = re.compile(
    r"(?:\babout|\bapproximately|\broughly|\baround|≈|~)\s*[+±]?"
    r"(?P<run>[−-]?\d[\d.,e-]*(?:\s*(?:[%×x]|[A-Za-z/²·]+)?\s*(?:–|/|to|-)\s*[+±]?[−-]?\d[\d.,e-]*)*)"
)
_APPROX_NEAR = re.compile(
    r"about|approximate|≈|~|measured once|measured then|one run|single run|not re-run"
)


def _heading_bodies(text: str) -> dict[str, str]:
    """Section heading (after "## ") -> its prose and tables, code left out."""
    bodies = {}
    for chunk in re.split(r"^## ", text, flags=re.M)[1:]:
        title = chunk.splitlines()[0]
        body = re.sub(r"```.*?```", "", chunk[len(title) :], flags=re.S)
        if "```python" in chunk:  # a Python example's numbers are checked: inputs and claims
            body += "\n".join(re.findall(r"```python(.*?)```", chunk, flags=re.S))
        bodies[title] = _PATH_OR_NAME.sub(lambda m: " " * len(m.group()), body)
    return bodies


def section_numbers(body: str) -> list[tuple[str, bool, int]]:
    """(number, marked approximate where it stands, position) for every number in ``body``."""
    marked = [m.span("run") for m in _APPROX_MARK.finditer(body)]
    found = []
    for m in _NUMBER.finditer(body):
        approx = any(a <= m.start() < b for a, b in marked)
        found.append((m.group().rstrip("."), approx, m.start()))
    return found


def registry_for(title: str) -> dict[str, Entry]:
    keys = [k for k in REGISTRY if title.startswith(k)]
    assert len(keys) == 1, f"README section {title!r} has no registry here (or several): {keys}"
    return REGISTRY[keys[0]]


@cache
def _readme() -> dict[str, str]:
    return _heading_bodies((ROOT / "README.md").read_text(encoding="utf-8"))


def _code_only(text: str) -> str:
    """``text`` with comments and docstrings blanked: a number only in prose pins nothing."""
    tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    lines = text.splitlines(keepends=True)
    starts = [0]
    for line in lines:
        starts.append(starts[-1] + len(line))
    out = list(text)
    previous = tokenize.NEWLINE
    for tok in tokens:
        docstring = tok.type == tokenize.STRING and previous in (
            tokenize.INDENT,
            tokenize.NEWLINE,
            tokenize.NL,
            tokenize.DEDENT,
        )
        if tok.type == tokenize.COMMENT or docstring:
            a = starts[tok.start[0] - 1] + tok.start[1]
            b = starts[tok.end[0] - 1] + tok.end[1]
            out[a:b] = [" "] * (b - a)
        if tok.type not in (tokenize.COMMENT, tokenize.NL):
            previous = tok.type
    return "".join(out)


@cache
def _function_source(ref: str) -> str:
    """The code of function ``ref`` ("file::name", any function of the file), its
    decorators (parametrize tables) included, comments and docstrings left out."""
    file, name = ref.split("::")
    text = (ROOT / "tests" / file).read_text(encoding="utf-8")
    lines = text.splitlines(keepends=True)
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.FunctionDef) and node.name == name:
            first = min([node.lineno] + [d.lineno for d in node.decorator_list])
            return _code_only("".join(lines[first - 1 : node.end_lineno]))
    raise AssertionError(f"{ref}: no such function")


def _benchmark_section(script: str) -> str:
    text = (ROOT / "benchmarks" / "README.md").read_text(encoding="utf-8")
    parts = [p for p in re.split(r"^### ", text, flags=re.M) if p.startswith(f"`{script}")]
    assert (ROOT / "benchmarks" / script).is_file(), f"benchmarks/{script} does not exist"
    assert parts, f"benchmarks/README.md has no '### `{script}`' section"
    return "\n".join(parts)


def _occurs(literal: str, text: str) -> bool:
    return re.search(rf"(?<![\w.]){re.escape(literal)}(?![\w]|\.\d)", text) is not None


def test_every_section_has_a_registry():
    for title in _readme():
        registry_for(title)
    titles = list(_readme())
    unused = [k for k in REGISTRY if not any(t.startswith(k) for t in titles)]
    assert not unused, f"registries for sections README no longer has: {unused}"


def test_every_number_is_accounted_for():
    loose = {}
    for title, body in _readme().items():
        registry = registry_for(title)
        missing = {n for n, approx, _ in section_numbers(body) if not approx} - registry.keys()
        if missing:
            loose[title] = sorted(missing)
    assert not loose, f"README numbers not pinned, not inputs, not marked approximate: {loose}"


def test_no_stale_entries():
    stale = {}
    for title, body in _readme().items():
        present = {n for n, _, _ in section_numbers(body)}
        extra = sorted(registry_for(title).keys() - present)
        if extra:
            stale[title] = extra
    assert not stale, f"no longer in README, delete: {stale}"


def _entries(kind):
    return [
        pytest.param(key, number, entry, id=f"{key[:12]}:{number}")
        for key, registry in REGISTRY.items()
        for number, entry in registry.items()
        if isinstance(entry, kind)
    ]


@pytest.mark.parametrize(("section", "number", "entry"), _entries(Asserted))
def test_claim_is_asserted_by_its_test(section, number, entry):
    assert _occurs(entry.literal, _function_source(entry.ref)), (
        f"README's {number} ({section}) is not asserted in {entry.ref} (looked for {entry.literal})"
    )


@pytest.mark.parametrize(("section", "number", "entry"), _entries(Bench))
def test_benchmark_number_is_recorded(section, number, entry):
    assert _occurs(entry.literal, _benchmark_section(entry.script)), (
        f"README's {number} ({section}) is not recorded under benchmarks/{entry.script} in "
        f"benchmarks/README.md (looked for {entry.literal})"
    )


def _called_approximate(body: str, position: int) -> bool:
    """Does the paragraph holding ``position`` call it approximate (for a table: the table
    or the paragraph that introduces it)?"""
    start = body.rfind("\n\n", 0, position)
    end = body.find("\n\n", position)
    paragraph = body[start + 1 : end if end >= 0 else len(body)]
    if paragraph.lstrip().startswith("|"):
        paragraph = body[body.rfind("\n\n", 0, max(start, 0)) + 1 : position] + paragraph
    return _APPROX_NEAR.search(paragraph) is not None


@pytest.mark.parametrize(("section", "number", "entry"), _entries(Approx))
def test_approximate_number_is_called_approximate(section, number, entry):
    body = next(b for t, b in _readme().items() if t.startswith(section))
    spots = [p for n, _, p in section_numbers(body) if n == number]
    assert spots and all(_called_approximate(body, p) for p in spots), (
        f"README's {number} ({section}, {entry.what}) is registered as approximate but the "
        "text near it does not say so"
    )


def test_the_extraction_finds_numbers_and_skips_code():
    text = (
        "## Flywheel inerters\nb = 6.0199 kg, range 0.33 – 87 312 kg, to 1e-12.\n"
        "`designs/x2.toml` and\n```sh\ndihw run 42\n```\nabout 5–10 s, ≈ 9800 A, 7.\n"
        "## Other\n7.5\n"
    )
    bodies = _heading_bodies(text)
    assert list(bodies) == ["Flywheel inerters", "Other"]
    found = [(n, a) for n, a, _ in section_numbers(bodies["Flywheel inerters"])]
    assert found == [
        ("6.0199", False),
        ("0.33", False),
        ("87 312", False),
        ("1e-12", False),
        ("5", True),
        ("10", True),
        ("9800", True),
        ("7", False),
    ]


def test_a_number_only_in_a_comment_or_docstring_pins_nothing():
    src = 'def t():\n    """README: 0.5"""\n    x = 1  # 0.25\n    assert x == 0.125\n'
    code = _code_only(src)
    assert _occurs("0.125", code)
    assert not _occurs("0.25", code) and not _occurs("0.5", code)
