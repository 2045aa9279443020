"""End to end: the bundled example project through ``dihw run`` (one shared run).

The module fixture copies the example and the files it names into a temporary
folder and runs it once; the tests read that run's report and cache, change
the car, and check the numbers against closed forms and the study.
"""

from __future__ import annotations

import base64
import dataclasses
import io
import json
import math
import re
import shutil

import numpy as np
import pytest

from dihw.cli import main
from dihw.pipeline.run import run_project
from dihw.vehicle import QuarterCar, stationary_rms

FILES = (
    "project_rack_pinion.toml",
    "eddy_rack_pinion_base.toml",
    "quarter_car_rear.toml",
    "full_car.toml",
)


@pytest.fixture(scope="module")
def example(tmp_path_factory, repo_root):
    src = tmp_path_factory.mktemp("project")
    for name in FILES:
        shutil.copy(repo_root / "designs" / name, src / name)
    out = src / "out"
    lines: list[str] = []
    result = run_project(src / FILES[0], out, log=lines.append)
    return {"dir": src, "out": out, "result": result, "log": lines}


def test_example_runs_every_stage_and_logs_progress(example):
    log = example["log"]
    for i, stage in enumerate(("flywheel", "eddy", "vehicle", "full_car"), start=1):
        assert f"[{i}/5] {stage}: computing" in "\n".join(log)
    assert log[-1] == f"report: {example['out'] / 'report.html'}"
    assert (example["out"] / "report.md").is_file()
    assert (example["out"] / "eddy" / "strut_curve.csv").is_file()


def test_flywheel_numbers_are_the_closed_form(example):
    fly = example["result"].results["flywheel"]
    rho, t, d_o, d_i, d_p = 2700.0, 0.005, 0.146, 0.020, 0.020
    b = math.pi * rho * t * (d_o**4 - d_i**4) / (8 * d_p**2)  # study §1, rack and pinion
    assert fly["inertance"] == pytest.approx(b, rel=1e-12)
    assert fly["inertance"] == pytest.approx(6.0199, abs=5e-5)
    assert fly["mass"] == pytest.approx(0.2218, abs=5e-5)
    assert fly["peak_speed"] == pytest.approx(100.0, rel=1e-12)  # r v = (2/d_p) × 1 m/s


def test_eddy_damping_is_the_fit_through_the_transmission(example):
    eddy = example["result"].results["eddy"]
    s, tq = np.array(eddy["speeds_rad_s"]), np.array(eddy["torque_N_m"])
    sel = s <= eddy["linear_max_speed"]
    c_rot = np.dot(s[sel], tq[sel]) / np.dot(s[sel], s[sel])
    assert eddy["c_rot"] == pytest.approx(c_rot, rel=1e-12)
    assert eddy["c_trans"] == pytest.approx(100.0**2 * c_rot, rel=1e-12)
    # the strut curve is F = r T at v = Ω / r
    assert np.allclose(eddy["velocity_m_s"], s / 100.0)
    assert np.allclose(eddy["force_N"], tq * 100.0)
    # the base magnets give a few hundred N·s/m, far below the 1500 N·s/m target (study §3)
    assert 100.0 < eddy["c_trans"] < 1000.0
    assert not next(c for c in eddy["checks"] if c["name"] == "damping target")["passed"]


def test_vehicle_reference_reproduces_the_study_and_lyapunov(example):
    veh = example["result"].results["vehicle"]
    rows = {(r["road"], r["variant"]): r for r in veh["rows"]}
    # source-study §5: passive car, b = 0, 0.1 m step: 2.0046 m/s², 1164.2 N, 0.0156 m
    ref = rows[("step", "reference")]
    assert ref["rms_acceleration"] == pytest.approx(2.0046, rel=1e-3)
    assert ref["rms_tyre_load"] == pytest.approx(1164.2, rel=2e-3)
    assert ref["overshoot_pct"] == pytest.approx(53.7161, rel=1e-3)
    fly, eddy = example["result"].results["flywheel"], example["result"].results["eddy"]
    lin = QuarterCar(b=fly["inertance"], c=1500.0 + eddy["c_trans"])  # damper = "parallel"
    exact = stationary_rms(lin, road_class="A", convention="iso", speed=20.0)
    assert veh["exact"]["linear"]["rms_acceleration"] == pytest.approx(
        float(exact["rms_acceleration"][0]), rel=1e-12
    )
    assert veh["variants"]["linear"]["b"] == pytest.approx(fly["inertance"])
    # the simulated random road agrees with the exact stationary RMS within the 5 s window's
    # sampling error (one realisation: a few per cent)
    sim = rows[("random", "linear")]["rms_acceleration"]
    assert sim == pytest.approx(veh["exact"]["linear"]["rms_acceleration"], rel=0.08)
    for road in ("step", "random"):
        for v in ("linear", "nonlinear", "free_play", "switching"):
            r = rows[(road, v)]
            change = 100 * (r["rms_tyre_load"] / rows[(road, "reference")]["rms_tyre_load"] - 1)
            assert r["change_rms_tyre_load_pct"] == pytest.approx(change, rel=1e-9)


def test_full_car_runs_the_device_at_every_corner(example):
    full = example["result"].results["full_car"]
    rows = {(r["road"], r["variant"]): r for r in full["rows"]}
    variants = ("reference", "linear", "nonlinear")
    assert set(rows) == {(a, b) for a in ("step", "random") for b in variants}
    for v in variants:
        step = rows[("step", v)]
        # the same step under both tracks excites no roll (symmetric car, the same curve at
        # every corner): exact zero up to round-off, against a heave acceleration of order 1 m/s²
        assert step["rms_roll_acceleration"] < 1e-9 * step["rms_heave_acceleration"]
        assert rows[("random", v)]["rms_roll_acceleration"] > 0.01
    # the inerter's extra damping lowers the deflection on both roads, as on the quarter car
    for v in ("linear", "nonlinear"):
        assert rows[("step", v)]["change_rms_deflection_pct"] < 0
        assert rows[("random", v)]["change_rms_deflection_pct"] < 0


def test_full_car_real_curve_against_the_linearised_device(example):
    """The eddy curve at every corner: near the linearised device on the ISO road, where the
    strut speeds stay low in the curve's near-linear part, and clearly not on the step, where
    they pass the fit range and the curve's peak (the force saturates below c_trans v)."""
    res = example["result"].results
    veh, eddy = res["vehicle"], res["eddy"]
    rows = {(r["road"], r["variant"]): r for r in res["full_car"]["rows"]}
    qc = {(r["road"], r["variant"]): r for r in veh["rows"]}
    keys = (
        "rms_heave_acceleration",
        "rms_pitch_acceleration",
        "rms_roll_acceleration",
        "rms_tyre_load",
        "rms_deflection",
    )

    def ratio(road, key):
        return rows[(road, "nonlinear")][key] / rows[(road, "linear")][key]

    v_lin = eddy["linear_velocity_range"][1]  # 1 m/s: the 100 rad/s fit range
    v_peak = eddy["velocity_m_s"][int(np.argmax(eddy["force_N"]))]  # 3.17 m/s
    # ISO road: strut speeds below 0.2 m/s (measured 0.18), where the curve's slope is
    # 522 N·s/m against the fit's 484: every RMS within 1 % of the linear one (measured
    # +0.5 heave, +0.8 pitch, +0.9 roll, -0.2 tyre, -0.9 % deflection); bound 3 %
    assert rows[("random", "nonlinear")]["max_strut_speed"] < 0.25 * v_lin
    for key in keys:
        assert abs(ratio("random", key) - 1) < 0.03, key
    # the steeper slope at low speed is more damping: less deflection than the fit's c
    assert ratio("random", "rms_deflection") < 1
    # step: strut speeds to 4.0 m/s, past the curve's peak, where the eddy force falls below
    # c_trans v: the body acceleration RMS drops by 4.9 % and the tyre load rises 1.4 %
    # (measured) against the linearised device
    assert rows[("step", "nonlinear")]["max_strut_speed"] > max(v_peak, 3 * v_lin)
    assert ratio("step", "rms_heave_acceleration") < 0.97
    assert ratio("step", "rms_tyre_load") > 1.01
    # the same changes as on the (rear) quarter car, within 1 % (measured: 0.6 % heave vs
    # body acceleration on the step, the rest below 0.3 %)
    for road in ("step", "random"):
        for fc_key, qc_key in (
            ("rms_heave_acceleration", "rms_acceleration"),
            ("rms_tyre_load", "rms_tyre_load"),
            ("rms_deflection", "rms_deflection"),
        ):
            qc_ratio = qc[(road, "nonlinear")][qc_key] / qc[(road, "linear")][qc_key]
            assert ratio(road, fc_key) == pytest.approx(qc_ratio, abs=0.01), (road, fc_key)


def test_full_car_replace_drops_the_car_damper(example):
    """``car.damper = "replace"``: the device alone (c_trans ≈ 460 N·s/m, or the curve) in
    place of the car's 1500 N·s/m, as on the quarter car: deflections rise by about half
    against the reference (measured over 1 s: +49 % linear, +44 % curve on the ISO road), and
    the step then drives the strut past the curve's 5 m/s (6.0 m/s measured), which the
    curve-range check reports."""
    from dihw.pipeline.project import load_project
    from dihw.pipeline.stage_fullcar import full_car_checks, full_car_rows

    res = example["result"].results
    project = load_project(example["dir"] / FILES[0])
    short = dataclasses.replace(
        project,
        car=project.car.model_copy(update={"damper": "replace"}),
        options=project.options.model_copy(update={"duration": 1.0}),
    )
    rows = {(r["road"], r["variant"]): r for r in full_car_rows(short, res)}
    for v in ("linear", "nonlinear"):
        assert rows[("random", v)]["change_rms_deflection_pct"] > 30.0
        assert rows[("step", v)]["change_rms_deflection_pct"] > 30.0
    top = res["eddy"]["velocity_m_s"][-1]
    assert rows[("step", "nonlinear")]["max_strut_speed"] > top
    worst = max(r["max_strut_speed"] for r in rows.values() if r["variant"] != "reference")
    checks = {
        c["name"]: c for c in full_car_checks(project, res["full_car"] | {"max_strut_speed": worst})
    }
    assert not checks["speed range of the damper curve (full car)"]["passed"]
    # the example's own run (parallel) stays inside the curve on both models
    assert {c["name"]: c["passed"] for c in res["vehicle"]["checks"]}[
        "speed range of the damper curve"
    ]
    assert {c["name"]: c["passed"] for c in res["full_car"]["checks"]}[
        "speed range of the damper curve (full car)"
    ]


def test_compiled_ahead_vehicle_stages_give_the_results_of_a_plain_run(example, tmp_path):
    """The example ran with its vehicle kernels compiled ahead in a second process (where
    :func:`dihw.pipeline.compile_ahead.available`); the stages run here, in this process
    alone, give the same rows to the last digit."""
    from dihw.pipeline.compile_ahead import available
    from dihw.pipeline.project import load_project
    from dihw.pipeline.stage_fullcar import full_car_rows
    from dihw.pipeline.stage_vehicle import run_vehicle

    log = "\n".join(example["log"])
    assert ("kernels compiled ahead" in log) == available()
    res = example["result"].results
    project = load_project(example["dir"] / FILES[0])
    upstream = {k: res[k] for k in ("flywheel", "eddy")}
    assert run_vehicle(project, upstream, tmp_path)["rows"] == res["vehicle"]["rows"]
    assert full_car_rows(project, upstream) == res["full_car"]["rows"]


def test_report_has_every_section_with_real_numbers(example):
    md = (example["out"] / "report.md").read_text()
    for title in (
        "## Summary",
        "## 1. Flywheel inerter",
        "## 2. Eddy-current damper",
        "## 3. Vehicle",
        "## Checks",
        "## Assumptions",
        "## Reproducibility",
    ):
        assert title in md
    res = example["result"].results
    assert f"| inertance b = r²J [kg] | {res['flywheel']['inertance']:.6g} |" in md
    assert f"{res['eddy']['c_trans']:.6g}" in md
    for check in (
        "flywheel mass",
        "flywheel hoop stress",
        "speed range of the damper curve",
        "damping target",
        "linear range on the random road",
    ):
        assert re.search(rf"\| {check} \| (PASS|FAIL) \|", md), check
    for key in example["result"].keys.values():
        assert key in md
    assert "| seeds.random_road | 1 |" in md
    assert "| versions.numpy |" in md
    assert "nan" not in md.split("## Reproducibility")[0].lower().replace("nanmean", "")


def test_car_only_change_reruns_only_the_vehicle(example):
    src = example["dir"]
    car = src / "quarter_car_rear.toml"
    car.write_text(car.read_text().replace('k = "22000 N/m"', 'k = "25000 N/m"'))
    lines: list[str] = []
    again = run_project(src / FILES[0], example["out"], log=lines.append)
    text = "\n".join(lines)
    assert "[1/5] flywheel: cache hit" in text
    assert "[2/5] eddy: cache hit" in text
    assert "[3/5] vehicle: computing" in text
    assert "[4/5] full_car: cache hit" in text  # the full car has its own car file
    # nothing computes before the vehicle stage, so nothing to compile ahead beside
    assert "compiled ahead" not in text
    assert again.keys["eddy"] == example["result"].keys["eddy"]
    assert again.keys["vehicle"] != example["result"].keys["vehicle"]
    assert again.hits == {"flywheel": True, "eddy": True, "vehicle": False, "full_car": True}


def test_target_change_reuses_every_stage_and_updates_the_verdict(example):
    src = example["dir"]
    path = src / FILES[0]
    text = path.read_text()
    c = example["result"].results["eddy"]["c_trans"]
    path.write_text(text.replace('damping = "1500 N*s/m"', f'damping = "{c:.6f} N*s/m"'))
    try:
        again = run_project(path, example["out"], log=None)
    finally:
        path.write_text(text)
    assert again.hits["eddy"] and again.hits["vehicle"]
    verdict = {ch["name"]: ch["passed"] for ch in again.results["eddy"]["checks"]}
    assert verdict["damping target"] is True


def test_cli_run_is_a_thin_layer(example, capsys):
    # everything cached (the car file of the previous test is the one hashed now)
    assert main(["run", str(example["dir"] / FILES[0]), "--out", str(example["out"])]) == 0
    out = capsys.readouterr().out
    assert out.count("cache hit") == 4 and "report: " in out


def _decoded_images(html: str) -> list[np.ndarray]:
    from PIL import Image

    return [
        np.asarray(Image.open(io.BytesIO(base64.b64decode(m))).convert("L"), dtype=float)
        for m in re.findall(r"data:image/png;base64,([A-Za-z0-9+/=]+)", html)
    ]


def test_html_report_is_self_contained_with_non_blank_plots(example):
    html = (example["out"] / "report.html").read_text()
    assert "http://" not in html and "https://" not in html
    images = _decoded_images(html)
    assert len(images) >= 4  # key figure, eddy curve, RMS changes, step response
    assert all(img.std() > 5.0 for img in images)


@pytest.mark.browser
def test_html_report_renders_in_headless_chromium(example, tmp_path):
    from test_pipeline_report import open_in_chromium

    shot = tmp_path / "report.png"
    seen = open_in_chromium(example["out"] / "report.html", shot)
    assert seen["errors"] == []
    assert len(seen["images"]) >= 4
    assert all(ok and w > 100 and h > 100 for ok, w, h in seen["images"])
    from PIL import Image

    assert np.asarray(Image.open(shot).convert("L"), dtype=float).std() > 5.0


def test_stage_results_are_json_in_the_cache(example):
    for stage, key in example["result"].keys.items():
        path = example["out"] / ".cache" / stage / key / "result.json"
        cached = json.loads(path.read_text())
        assert cached["elapsed_s"] >= 0
        # verdicts are not cached: they are re-judged against the targets on every run
        assert "checks" not in cached and example["result"].results[stage]["checks"]


def test_readme_example_numbers(example):
    """Every number README's main-job section quotes for the example, at the precision
    quoted (README: "What the example gives")."""
    res = example["result"].results
    fly, eddy = res["flywheel"], res["eddy"]
    assert fly["inertance"] == pytest.approx(6.0199, abs=5e-5)
    assert fly["mass"] == pytest.approx(0.2218, abs=5e-5)
    assert fly["stress_margin"] == pytest.approx(2296, abs=0.5)
    # the default curve model, q3d (the section model gave 461, R² 0.990, peak ~230 rad/s,
    # a fit 11.7 % under the low-speed model)
    assert eddy["model"] == "q3d"
    assert eddy["c_trans"] == pytest.approx(484, abs=0.5)
    assert eddy["r2"] == pytest.approx(0.9965, abs=5e-5)
    assert eddy["peak_speed"] == pytest.approx(315, abs=5)  # "about 315 rad/s"
    # the fit lies 7.3 % under the low-speed model: the curve bends inside the fit range
    assert 100 * (eddy["c_rot"] / eddy["c_rot_low_speed"] - 1) == pytest.approx(-7.3, abs=0.05)
    rows = {(r["road"], r["variant"]): r for r in res["vehicle"]["rows"]}
    quoted = {
        ("step", "nonlinear", "rms_deflection"): -12.4,
        ("random", "nonlinear", "rms_deflection"): -15.3,
        ("step", "nonlinear", "rms_acceleration"): 1.5,
        ("random", "nonlinear", "rms_acceleration"): 3.8,
        ("step", "switching", "rms_acceleration"): -2.5,
    }
    for (road, variant, metric), pct in quoted.items():
        got = rows[(road, variant)][f"change_{metric}_pct"]
        assert got == pytest.approx(pct, abs=0.05), (road, variant, metric)
    assert rows[("step", "reference")]["rms_acceleration"] == pytest.approx(2.0046, abs=5e-5)
    full = {(r["road"], r["variant"]): r for r in res["full_car"]["rows"]}
    for key in (
        "rms_heave_acceleration",
        "rms_pitch_acceleration",
        "rms_roll_acceleration",
        "rms_tyre_load",
        "rms_deflection",
    ):  # "on the ISO road the two agree within 1 %"
        ratio = full[("random", "nonlinear")][key] / full[("random", "linear")][key]
        assert abs(ratio - 1) < 0.01, key
    # "on the step the real curve (strut speeds of 4 m/s, past its force peak at 3.2 m/s)"
    assert full[("step", "nonlinear")]["max_strut_speed"] == pytest.approx(4, abs=0.5)
    v_peak = eddy["velocity_m_s"][int(np.argmax(eddy["force_N"]))]
    assert v_peak == pytest.approx(3.2, abs=0.05)
    step = full[("step", "nonlinear")]["rms_heave_acceleration"]
    assert 100 * (step / full[("step", "linear")]["rms_heave_acceleration"] - 1) == pytest.approx(
        -5, abs=0.5
    )  # "lowers the heave RMS by 5 %"


def test_fit_check_reports_the_bend_inside_the_fit_range(example):
    """The check compares the fit over 0–100 rad/s with the low-speed model (not the first
    point, which lies on it by construction): the example's curve (the default q3d model)
    bends by 7.28 %, inside the 10 % damping tolerance, so the check passes; a 5 % tolerance
    fails and says why. (The section model's curve bent by 11.7 % and failed at 10 %.)"""
    import dataclasses

    from dihw.pipeline.project import load_project
    from dihw.pipeline.stage_eddy import eddy_checks

    eddy = example["result"].results["eddy"]
    check = {c["name"]: c for c in eddy["checks"]}["linear fit against the low-speed model"]
    assert check["passed"] and "-7.28 %" in check["detail"]
    project = load_project(example["dir"] / FILES[0])
    tight = dataclasses.replace(
        project, targets=project.targets.model_copy(update={"damping_tolerance_pct": 5.0})
    )
    again = {c["name"]: c for c in eddy_checks(tight, dict(eddy))}
    assert not again["linear fit against the low-speed model"]["passed"]
    assert "bends inside the fit range" in again["linear fit against the low-speed model"]["detail"]
    # a straight curve on its low-speed line passes at any tolerance; one that saturates
    # inside the fit range fails
    s = np.linspace(0.0, 200.0, 9)
    straight = dict(eddy, speeds_rad_s=s.tolist(), torque_N_m=(0.05 * s).tolist(), c_rot=0.05)
    straight |= {"c_rot_low_speed": 0.05, "linear_max_speed": 100.0}
    assert {c["name"]: c for c in eddy_checks(project, straight)}[
        "linear fit against the low-speed model"
    ]["passed"]
    bent = dict(straight, torque_N_m=(5.0 * np.tanh(0.01 * s)).tolist(), c_rot=0.0421)
    assert not {c["name"]: c for c in eddy_checks(project, bent)}[
        "linear fit against the low-speed model"
    ]["passed"]


def test_a_truncated_artifact_is_recomputed_not_published(example):
    """A broken PNG behind an intact result.json (issue 16, finding 2): the next run says the
    entry is damaged, recomputes that stage alone (same key: the later stages stay hits) and
    publishes a sound figure, which the report embeds."""
    from PIL import Image

    out, key = example["out"], example["result"].keys["eddy"]
    png = out / ".cache" / "eddy" / key / "eddy_curve.png"
    good = png.read_bytes()
    png.write_bytes(good[:100])
    lines: list[str] = []
    again = run_project(example["dir"] / FILES[0], out, log=lines.append)
    text = "\n".join(lines)
    assert f"[2/5] eddy: cache entry {key[:12]} is damaged (eddy_curve.png has 100 bytes" in text
    assert "[2/5] eddy: computing" in text and again.hits["flywheel"] and again.hits["vehicle"]
    assert again.results["eddy"]["c_trans"] == example["result"].results["eddy"]["c_trans"]
    Image.open(out / "eddy" / "eddy_curve.png").verify()
    assert len(_decoded_images((out / "report.html").read_text())) >= 4
