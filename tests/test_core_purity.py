"""The controller core is sans-IO and MicroPython-clean: checked on its source."""

import ast
from pathlib import Path

CORE = Path(__file__).resolve().parent.parent / "src" / "conro" / "core"
# The only modules outside the core that it may import: both exist on MicroPython.
ALLOWED = {"array", "math", "struct"}
FORBIDDEN_CALLS = {"open", "print", "input", "eval", "exec"}


def core_files():
    files = sorted(CORE.glob("*.py"))
    assert files
    return files


def test_core_imports_nothing_outside_itself():
    for path in core_files():
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level > 0:
                    continue  # relative: inside the core
                names = [node.module]
            else:
                continue
            for name in names:
                assert name.split(".")[0] in ALLOWED, f"{path.name} imports {name}"


def test_core_avoids_what_micropython_lacks_and_does_no_io():
    for path in core_files():
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            assert not isinstance(node, ast.Match), f"{path.name}: match statement"
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
                assert node.func.id not in FORBIDDEN_CALLS, f"{path.name}: {node.func.id}()"
