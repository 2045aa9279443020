"""Atomic writers: complete files or none."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pytest

from dihw.io.atomic import write_figure


def test_write_figure_writes_png_and_closes(tmp_path):
    fig, ax = plt.subplots(dpi=50)
    ax.plot([0, 1], [0, 1])
    path = write_figure(fig, tmp_path / "sub" / "a.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not plt.fignum_exists(fig.number)
    assert [p.name for p in path.parent.iterdir()] == ["a.png"]


def test_write_figure_failure_leaves_nothing_and_closes(tmp_path, monkeypatch):
    fig, _ = plt.subplots()

    def broken(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(fig, "savefig", broken)
    with pytest.raises(KeyboardInterrupt):
        write_figure(fig, tmp_path / "b.png")
    assert list(tmp_path.iterdir()) == []
    assert not plt.fignum_exists(fig.number)
