"""Keep numba's on-disk cache of the kernels in step with their sources.

numba decides whether a cached function is still valid from the file that defines it, but the
kernels inline functions of other modules (the bit–rock law into the integrator, the integrator
into the environment kernel): after an edit of ``bit_rock.py`` alone, a cached integrator would be
loaded with the old law. So the cache of this package lives in a directory named after a hash of
every kernel source, below ``NUMBA_CACHE_DIR`` when it is set and below the user cache directory
(``$XDG_CACHE_HOME`` or ``~/.cache``) otherwise. :func:`configure` runs on ``import drill_env``,
before any kernel is compiled.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

__all__ = ["KERNEL_SOURCES", "kernel_source_hash", "configure"]

_HERE = Path(__file__).resolve().parent
#: the modules whose numba functions are compiled into each other, and those whose module-level
#: constants the kernels freeze at compile time (units: RPM; the env spec: layout and names)
KERNEL_SOURCES = ("bit_rock.py", "integrator.py", "envs/kernel.py", "metrics.py", "units.py", "envs/spec.py")


def kernel_source_hash(names: tuple[str, ...] = KERNEL_SOURCES, salt: bytes = b"", digits: int = 16) -> str:
    """SHA-256 over ``salt`` and the package sources ``names`` (default: the kernels; first ``digits`` hex digits)."""
    h = hashlib.sha256(salt)
    for name in names:
        h.update(name.encode())
        h.update((_HERE / name).read_bytes())
    return h.hexdigest()[:digits]


def configure() -> str:
    """Point numba's cache at the directory of the current kernel sources; returns it."""
    import numba

    base = numba.config.CACHE_DIR or os.path.join(os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
                                                  "drill_env", "numba")
    if os.path.basename(os.path.normpath(base)).startswith("drill_env-"):
        base = os.path.dirname(os.path.normpath(base))  # already configured (a re-import)
    path = os.path.join(base, "drill_env-" + kernel_source_hash())
    numba.config.CACHE_DIR = path
    # numba re-reads its configuration from the environment whenever a NUMBA_* variable changes,
    # and child processes read it afresh: the environment must say the same
    os.environ["NUMBA_CACHE_DIR"] = path
    return path
