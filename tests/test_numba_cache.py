"""numba's cache of the kernels is keyed on every kernel source (drill_env._numba_cache)."""

import hashlib
from pathlib import Path

import numba

import drill_env
from drill_env._numba_cache import KERNEL_SOURCES, configure, kernel_source_hash


def test_cache_directory_is_named_after_every_kernel_source():
    root = Path(drill_env.__file__).parent
    h = hashlib.sha256()
    for name in KERNEL_SOURCES:
        h.update(name.encode())
        h.update((root / name).read_bytes())
    assert kernel_source_hash() == h.hexdigest()[:16]
    assert numba.config.CACHE_DIR.endswith("drill_env-" + kernel_source_hash())
    # every module that defines a cached kernel is hashed (the law is inlined into the integrator)
    for p in root.rglob("*.py"):
        if "cache=True" in p.read_text():
            assert str(p.relative_to(root)) in KERNEL_SOURCES, p
    # configuring again does not nest the directory
    before = numba.config.CACHE_DIR
    assert configure() == before
