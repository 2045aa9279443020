"""Exceptions raised by dihw.

Every error a user can cause by what they pass in is an :class:`InputError`
that names the offending field and value, so that one message says what to
fix. The CLI turns any :class:`DihwError` into one line on stderr and exit
code 2.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "DataFileError",
    "DihwError",
    "InputError",
    "MissingDependencyError",
    "SolverError",
]


class DihwError(Exception):
    """Base class of every error dihw raises on purpose."""


class InputError(DihwError, ValueError):
    """A user-supplied value is invalid.

    Parameters
    ----------
    field : str
        Dotted name of the field (``"flywheel.d_i"``, ``"column 'mass'"``).
    value : Any
        The offending value, shown with ``repr``.
    reason : str
        What is wrong and, where possible, how to fix it.
    """

    def __init__(self, field: str, value: Any, reason: str) -> None:
        self.field = field
        self.value = value
        self.reason = reason
        super().__init__(f"{field} = {value!r}: {reason}")

    def __reduce__(self):
        # pickled across worker processes (pools, Dask): rebuild from the three fields,
        # not from the formatted message the base class would pass back
        return (InputError, (self.field, self.value, self.reason))


class DataFileError(InputError):
    """A data file (CSV, log, mesh) is malformed; names the file and, if known, the row."""

    def __init__(
        self, path: str, field: str, value: Any, reason: str, row: int | None = None
    ) -> None:
        where = f"{path}" + (f", row {row}" if row is not None else "")
        self.path = path
        self.row = row
        self._file_field = field
        super().__init__(f"{where}: {field}", value, reason)

    def __reduce__(self):
        return (DataFileError, (self.path, self._file_field, self.value, self.reason, self.row))


class SolverError(DihwError, RuntimeError):
    """A numerical solve failed or produced a result that failed its own checks."""


class MissingDependencyError(DihwError, ImportError):
    """An optional dependency needed by the called function is not installed."""
