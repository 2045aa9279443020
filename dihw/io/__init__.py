"""Readers and writers at the edges of dihw (files in, files out)."""

from dihw.io.atomic import atomic_path, write_json, write_text
from dihw.io.toml_file import load_toml

__all__ = ["atomic_path", "load_toml", "write_json", "write_text"]
