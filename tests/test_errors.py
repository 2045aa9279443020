"""Errors cross process boundaries intact (worker pools and Dask pickle them)."""

from __future__ import annotations

import pickle
from concurrent.futures import ProcessPoolExecutor

import pytest

from dihw.errors import DataFileError, InputError


def _raise_input_error(value: float) -> None:
    raise InputError("magnets.gap", value, "must be > 0 m")


def test_input_error_round_trips_through_pickle():
    err = pickle.loads(pickle.dumps(InputError("flywheel.d_i", 0.2, "must be < d_o")))
    assert type(err) is InputError
    assert (err.field, err.value, err.reason) == ("flywheel.d_i", 0.2, "must be < d_o")
    assert str(err) == "flywheel.d_i = 0.2: must be < d_o"


def test_data_file_error_round_trips_through_pickle():
    src = DataFileError("rig.csv", "column 'x_mm'", float("nan"), "is NaN", row=7)
    err = pickle.loads(pickle.dumps(src))
    assert type(err) is DataFileError
    assert (err.path, err.row, err.reason) == ("rig.csv", 7, "is NaN")
    assert str(err) == str(src) == "rig.csv, row 7: column 'x_mm' = nan: is NaN"


def test_input_error_raised_in_a_worker_arrives_as_itself():
    # an unpicklable error used to break the whole pool (BrokenProcessPool) instead
    with ProcessPoolExecutor(max_workers=1) as pool:
        future = pool.submit(_raise_input_error, -1.0)
        with pytest.raises(InputError, match=r"magnets\.gap = -1\.0: must be > 0 m"):
            future.result()
