"""planner/ is laid out by idea: a small root, and wings that each state their idea and their names."""

import importlib
import pkgutil
from pathlib import Path

import planner

ROOT = Path(planner.__file__).parent
MAX_ROOT_MODULES = 5  # besides __init__: what every wing shares (arrays, exceptions, _ops, _validate)


def _wings() -> list[str]:
    return sorted(m.name for m in pkgutil.iter_modules(planner.__path__) if m.ispkg)


def test_the_root_holds_only_the_shared_modules():
    modules = sorted(p.stem for p in ROOT.glob("*.py") if p.stem != "__init__")
    assert len(modules) <= MAX_ROOT_MODULES, f"planner/ holds {modules}: give each module a wing"


def test_every_wing_states_its_idea_and_lists_its_public_names():
    wings = _wings()
    assert {"model", "reward", "optimise", "learning", "synthetic", "bench", "baselines"} <= set(wings)
    for name in wings:
        face = importlib.import_module(f"planner.{name}")
        assert (face.__doc__ or "").strip(), f"planner.{name} has no docstring saying its idea"
        names = getattr(face, "__all__", None)
        assert names, f"planner.{name} has no __all__"
        missing = [n for n in names if not hasattr(face, n)]
        assert not missing, f"planner.{name}.__all__ names what it does not define: {missing}"


def test_the_root_face_exports_only_what_it_defines():
    assert all(hasattr(planner, n) for n in planner.__all__)
    assert planner.learn.__module__ == "planner.learning.incremental"  # the function, not a module
