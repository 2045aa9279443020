"""Loading TOML design files with errors that name the file and the line."""

from __future__ import annotations

import os
import tomllib
from pathlib import Path
from typing import Any

from dihw.errors import InputError

__all__ = ["load_toml"]


def load_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read the TOML file at ``path`` into a dict.

    Raises
    ------
    InputError
        If the file does not exist or is not valid TOML (the message carries
        the parser's line and column).
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file", str(path), "does not exist or is not a file")
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise InputError("file", str(path), f"is not valid TOML: {exc}") from None
