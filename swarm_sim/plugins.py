"""Finding controllers: the built-in ones, installed packages' and a scenario's own modules.

A package makes its controllers available by declaring an entry point in the group
``swarm_sim.controllers`` (``my_law = "my_package.my_law"``: a module whose ``@register``
decorators run on import, or ``"my_package.my_law:MyLaw"``: a :class:`swarm_sim.api.Controller`
subclass, registered under the entry point's name if it did not register itself). A scenario can
name further modules with ``controller_modules:`` (dotted module names, or ``.py`` files relative
to the scenario file). swarm-sim's own controllers are declared the same way.

swarm-sim's own laws are the subpackage :mod:`swarm_sim.controllers` (the repository's top-level
``controllers/`` folder, installed inside swarm-sim's namespace so that no generic top-level name
lands in site-packages). Scenario files written when it was installed as a top-level
``controllers`` package (``controller_modules: [controllers.los_pid]``) keep working: such a name
is read as ``swarm_sim.controllers.los_pid`` unless an importable ``controllers`` package of the
user's own holds it.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import warnings
from importlib.metadata import entry_points
from pathlib import Path

from swarm_sim.api import CONTROLLERS, Controller, register

ENTRY_POINT_GROUP = "swarm_sim.controllers"
_BUILTIN = "swarm_sim.controllers"  # this repository's package, also declared as entry points
_LEGACY_PREFIX = "controllers."  # its top-level name before it moved into swarm_sim
_failures: dict[str, str] = {}  # entry point -> why it did not load
_distributions: dict[str, str] = {}  # module of an entry point -> the distribution declaring it
_loaded = False


def _load_entry_points() -> None:
    global _loaded
    if _loaded:
        return
    _loaded = True
    importlib.import_module(_BUILTIN)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.dist is not None and not ep.module.startswith(_BUILTIN):
            _distributions[ep.module] = ep.dist.name
        try:
            obj = ep.load()
        except Exception as exc:  # a broken third-party package must not hide the others
            _failures[ep.name] = f"{ep.value}: {type(exc).__name__}: {exc}"
            continue
        if isinstance(obj, type) and issubclass(obj, Controller) and obj not in CONTROLLERS.values():
            register(ep.name)(obj)


def available() -> dict[str, type[Controller]]:
    """Every controller found so far (built-in, entry points, imported modules), by name."""
    _load_entry_points()
    return dict(CONTROLLERS)


def origin(cls: type[Controller]) -> str:
    """Where a registered controller comes from: ``built-in``, ``installed: <distribution>``
    (an entry point), ``scenario file`` (a ``.py`` a scenario names) or ``module <name>``."""
    module = cls.__module__
    if module == _BUILTIN or module.startswith(_BUILTIN + "."):
        return "built-in"
    if module in _distributions:
        return f"installed: {_distributions[module]}"
    if module.startswith("swarm_sim_user_"):
        return "scenario file"
    return f"module {module}"


def controller_class(name: str) -> type[Controller]:
    """The controller registered as ``name``; ``KeyError`` with the known names otherwise."""
    found = available()
    if name not in found:
        broken = "".join(f"; entry point {k} failed to load ({why})" for k, why in _failures.items())
        raise KeyError(f"unknown controller {name!r}; expected one of {', '.join(sorted(found))}{broken}")
    return found[name]


def import_module(spec: str, base_dir: Path) -> str:
    """Import a controller module named in a scenario: a dotted name, or a ``.py`` file relative
    to ``base_dir``; returns the module's name in ``sys.modules``. Raises ``ImportError`` with
    the reason."""
    if spec.endswith(".py"):
        path = (base_dir / spec).resolve()
        if not path.is_file():
            raise ImportError(f"no file {spec} next to the scenario")
        name = f"swarm_sim_user_{path.stem}_{abs(hash(str(path))):x}"
        if name in sys.modules:
            return name
        module_spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(module_spec)
        sys.modules[name] = module
        try:
            module_spec.loader.exec_module(module)
        except Exception as exc:
            del sys.modules[name]
            raise ImportError(f"{spec}: {type(exc).__name__}: {exc}") from exc
        return name
    try:
        return importlib.import_module(_legacy_builtin(spec) or spec).__name__
    except Exception as exc:
        raise ImportError(f"{spec}: {type(exc).__name__}: {exc}") from exc


def _legacy_builtin(spec: str) -> str | None:
    """``swarm_sim.controllers.X`` for an old scenario's ``controllers.X`` that names one of the
    built-in modules, unless the user's own top-level ``controllers`` package provides it."""
    if not spec.startswith(_LEGACY_PREFIX):
        return None
    new = _BUILTIN + "." + spec[len(_LEGACY_PREFIX):]
    try:
        if importlib.util.find_spec(new) is None:
            return None
    except ModuleNotFoundError:
        return None
    own = importlib.import_module(_BUILTIN)
    try:
        theirs = importlib.util.find_spec("controllers")
    except (ImportError, ValueError):
        theirs = None
    if theirs is not None and theirs.origin != own.__file__:
        try:
            if importlib.util.find_spec(spec) is not None:
                return None  # a user's own controllers package with that module
        except ModuleNotFoundError:
            pass
    warnings.warn(f"controller module {spec!r} is now {new!r} (swarm-sim's controllers moved into "
                  "its namespace); the old name still works", DeprecationWarning, stacklevel=3)
    return new
