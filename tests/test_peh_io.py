"""Atomic writes: a reader sees the old content or the new, and a failure leaves the old."""

import pytest

from peh_io import atomic_dir, atomic_path, write_files, write_text


def test_write_replaces_and_leaves_no_temporary(tmp_path):
    p = tmp_path / "x"
    write_text(p, "a")
    write_text(p, "b")
    assert p.read_text() == "b" and sorted(x.name for x in tmp_path.iterdir()) == ["x"]


def test_a_failed_write_keeps_the_old_file(tmp_path):
    p = tmp_path / "summary.json"
    write_text(p, "old")
    with pytest.raises(RuntimeError), atomic_path(p) as tmp:
        tmp.write_text("half")
        raise RuntimeError("killed mid-write")
    assert p.read_text() == "old" and [x.name for x in tmp_path.iterdir()] == ["summary.json"]


def test_write_files_leaves_nothing_when_a_write_fails(tmp_path):
    with pytest.raises(TypeError):
        write_files(tmp_path, {"a.csv": b"1\n", "b.json": "not bytes"})
    assert list(tmp_path.iterdir()) == []
    paths = write_files(tmp_path / "new", {"a.csv": b"1\n"})
    assert [p.name for p in (tmp_path / "new").iterdir()] == ["a.csv"]
    assert paths[0].read_bytes() == b"1\n"


def test_a_directory_is_replaced_whole_or_not_at_all(tmp_path):
    target = tmp_path / "frames"
    with atomic_dir(target) as d:
        (d / "a.vtu").write_text("1")
    with pytest.raises(RuntimeError), atomic_dir(target) as d:
        (d / "b.vtu").write_text("2")
        raise RuntimeError("failed half way")
    assert [p.name for p in target.iterdir()] == ["a.vtu"]
    with atomic_dir(target) as d:
        (d / "c.vtu").write_text("3")
    assert [p.name for p in target.iterdir()] == ["c.vtu"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frames"]
