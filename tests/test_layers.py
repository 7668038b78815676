"""The package's layers point one way (envs -> agents/replay -> curricula -> program -> host loop ->
applications): every ``asp_jax`` import of every module, at module level or inside a function, goes to
its own layer or one below. The applications (``asp_jax.apps``) are the top; the core imports none."""

import ast
from pathlib import Path

import asp_jax

ROOT = Path(asp_jax.__file__).parent
# lowest first; a module's layer is that of its longest matching prefix
LAYERS = [
    ["errors", "files", "_runtime", "config"],
    ["envs", "sharding"],
    ["replay", "agents", "hindsight", "rollout", "evaluate", "diversity"],
    ["curricula"],
    ["program"],
    ["checkpoint", "rundir", "train"],
    ["apps"],
]
RANK = {name: i for i, names in enumerate(LAYERS) for name in names}


def layer(module: str) -> int:
    parts = module.split(".")[1:]  # without "asp_jax"
    for n in range(len(parts), 0, -1):
        if ".".join(parts[:n]) in RANK:
            return RANK[".".join(parts[:n])]
    raise AssertionError(f"{module}: in no layer of tests/test_layers.py (add it)")


def imports(path: Path, module: str) -> set[str]:
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("asp_jax.")}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            if base == "asp_jax" or base in ("asp_jax.apps", "asp_jax.envs", "asp_jax.agents", "asp_jax.curricula"):
                out |= {f"{base}.{a.name}" for a in node.names}
            elif base.startswith("asp_jax."):
                out.add(base)
    return out


def modules():
    for path in sorted(ROOT.rglob("*.py")):
        rel = path.relative_to(ROOT.parent).with_suffix("")
        name = ".".join(rel.parts).removesuffix(".__init__")
        if name != "asp_jax":
            yield path, name


def test_every_import_points_down():
    wrong = []
    for path, name in modules():
        for target in imports(path, name):
            if layer(target) > layer(name):
                wrong.append(f"{name} (layer {layer(name)}) imports {target} (layer {layer(target)})")
    assert not wrong, "\n".join(wrong)


def test_the_check_sees_an_upward_import(tmp_path):
    """The test can fail: an env importing the program is caught."""
    bad = tmp_path / "bad.py"
    bad.write_text("def f():\n    from asp_jax import program\n    from asp_jax.apps import cli\n")
    found = imports(bad, "asp_jax.envs.bad")
    assert {"asp_jax.program", "asp_jax.apps.cli"} <= found
    assert all(layer(t) > layer("asp_jax.envs.bad") for t in found)
