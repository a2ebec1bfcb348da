import os
import time

from auvtrack import _jit_cache


def test_digest_changes_with_compiled_sources_only(tmp_path):
    (tmp_path / "a.py").write_text("from numba import njit\n@njit\ndef f(): return 1\n")
    (tmp_path / "b.py").write_text("x = 1\n")
    d0 = _jit_cache.source_digest(tmp_path)
    (tmp_path / "b.py").write_text("x = 2\n")
    assert _jit_cache.source_digest(tmp_path) == d0
    (tmp_path / "a.py").write_text("from numba import njit\n@njit\ndef f(): return 2\n")
    assert _jit_cache.source_digest(tmp_path) != d0


def test_prune_keeps_the_most_recent(tmp_path):
    now = time.time()
    for i in range(8):
        d = tmp_path / f"v{i}"
        d.mkdir()
        os.utime(d, (now - 100 + i, now - 100 + i))
    _jit_cache.prune(tmp_path, keep=3)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v5", "v6", "v7"]


def test_the_package_cache_is_keyed_by_its_sources():
    from pathlib import Path

    import auvtrack

    digest = _jit_cache.source_digest(Path(auvtrack.__file__).parent)
    assert os.environ.get("NUMBA_CACHE_DIR") or _jit_cache.CACHE_DIR.endswith(digest)
