"""Loading a model folder's stand-alone scripts (``derive.py``, ``assets/make_hull.py``) in tests."""

import importlib.util
from pathlib import Path


def load_script(path: Path, name: str | None = None):
    """The module of the script at ``path`` under ``name`` (default: its stem), not registered in
    ``sys.modules`` (two models' ``make_hull.py`` do not shadow each other)."""
    spec = importlib.util.spec_from_file_location(name or Path(path).stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
