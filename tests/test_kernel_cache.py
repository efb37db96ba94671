"""numba's cache stays consistent with the kernels' sources (seamanip.kernel_cache)."""

from __future__ import annotations

import shutil
from pathlib import Path

from seamanip import kernel_cache as kc

PKG = Path(kc.__file__).resolve().parent


def test_kernel_module_list_is_complete():
    """Every package module with a cached numba kernel is in KERNEL_MODULES."""
    found = sorted(str(p.relative_to(PKG)) for p in PKG.rglob("*.py")
                   if p.name != "kernel_cache.py" and "cache=True" in p.read_text())
    assert found == sorted(kc.KERNEL_MODULES)


def _copy_package(tmp_path: Path) -> Path:
    pkg = tmp_path / "pkg"
    for rel in kc.KERNEL_MODULES:
        (pkg / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(PKG / rel, pkg / rel)
    return pkg


def test_a_changed_source_removes_every_kernel_modules_cache(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    pkg = _copy_package(tmp_path)
    assert not kc.ensure_fresh(pkg)  # nothing cached yet; the stamps are written
    caches = []
    for rel in kc.KERNEL_MODULES:  # fake cache files of each module, and a bystander
        d = (pkg / rel).parent / "__pycache__"
        stem = Path(rel).stem
        caches += [d / f"{stem}.f-10.py311.nbi", d / f"{stem}.f-10.py311.1.nbc"]
        (d / "other.cpython-311.pyc").write_bytes(b"x")
    for c in caches:
        c.write_bytes(b"x")
    assert not kc.ensure_fresh(pkg)  # sources unchanged: the cache stays
    assert all(c.exists() for c in caches)
    # one callee changes (as an edit or a pull would): every kernel module's cache goes,
    # the modules in the same directory as the changed one and the callers elsewhere
    p = pkg / "dynamics/kernels.py"
    p.write_text(p.read_text() + "\n# changed\n")
    assert kc.ensure_fresh(pkg)
    assert not any(c.exists() for c in caches)
    assert all(((pkg / r).parent / "__pycache__" / "other.cpython-311.pyc").exists()
               for r in kc.KERNEL_MODULES)
    assert not kc.ensure_fresh(pkg)  # and once only


def test_numba_cache_dir_is_kept_consistent_too(tmp_path, monkeypatch):
    from numba.core.caching import _CacheLocator

    pkg = _copy_package(tmp_path)
    user = tmp_path / "numba-cache"
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(user))
    kc.ensure_fresh(pkg)
    src = pkg / "tether/splash_zone.py"
    d = user / _CacheLocator.get_suitable_cache_subpath(str(src))
    c = d / "splash_zone.g-5.py311.nbi"
    c.write_bytes(b"x")
    (pkg / "tether/kernels.py").write_text("# changed\n")
    assert kc.ensure_fresh(pkg) and not c.exists()
