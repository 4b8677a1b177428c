import os
import tempfile

# numba's on-disk cache must be writable (a read-only site-packages would make cache=True fail)
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(tempfile.gettempdir(), "drill_env_numba_cache"))
os.environ.setdefault("DRILL_ENV_POOL_CACHE", os.path.join(tempfile.gettempdir(), "drill_env_pool_cache"))

import pytest

from drill_env.config import default_config


@pytest.fixture(scope="session")
def paper():
    return default_config()


@pytest.fixture
def sweep_entry_points(monkeypatch):
    """The sweep controllers as pyproject.toml declares them, in place of the installed metadata
    (an editable install's entry points are refreshed only by pip install)."""
    import importlib.metadata
    import tomllib
    from pathlib import Path

    from drill_env.sweep import ENTRY_POINT_GROUP

    project = tomllib.loads((Path(__file__).resolve().parent.parent / "pyproject.toml").read_text())["project"]
    declared = project["entry-points"][ENTRY_POINT_GROUP]
    eps = importlib.metadata.EntryPoints(importlib.metadata.EntryPoint(n, v, ENTRY_POINT_GROUP) for n, v in declared.items())
    real = importlib.metadata.entry_points

    def entry_points(**params):
        if params.get("group") == ENTRY_POINT_GROUP:
            return eps
        return real(**params)

    monkeypatch.setattr(importlib.metadata, "entry_points", entry_points)
    return declared
