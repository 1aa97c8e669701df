"""Reading the assignments' source notebooks: their solutions and their check calls."""

import ast
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted((ROOT / "exercises").glob("*/*.ipynb"))
ASSIGNMENTS = [path.stem for path in SOURCES]


def cells(assignment):
    """The cells of an assignment's source notebook."""
    path = ROOT / "exercises" / assignment / f"{assignment}.ipynb"
    return json.loads(path.read_text())["cells"]


def nbgrader(cell):
    return cell.get("metadata", {}).get("nbgrader", {})


def source(cell):
    text = cell["source"]
    return "".join(text) if isinstance(text, list) else text


def solutions(assignment):
    """The namespace left by running the notebook's imports and solution cells (the instructor's answers)."""
    namespace = {}
    for cell in cells(assignment):
        meta = nbgrader(cell)
        if cell["cell_type"] == "code" and (meta.get("solution") or meta.get("grade_id") == "imports"):
            exec(compile(source(cell), f"<{assignment}:{meta['grade_id']}>", "exec"), namespace)
    return namespace


def check_calls(assignment):
    """``(cell grade_id, check id, [argument source])`` for every ``check(...)`` in the test cells."""
    calls = []
    for cell in cells(assignment):
        meta = nbgrader(cell)
        if not (meta.get("grade") and not meta.get("solution")):
            continue
        for node in ast.walk(ast.parse(source(cell))):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "check":
                calls.append((meta["grade_id"], node.args[0].value,
                              [ast.unparse(arg) for arg in node.args[1:]]))
    return calls


def objects(namespace, args):
    """The objects a check call passes, evaluated in ``namespace``."""
    return tuple(eval(arg, namespace) for arg in args)
