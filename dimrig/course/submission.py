"""What of a submitted chapter notebook is graded, decided from the notebook alone.

Which exercises a submission has comes from `REGISTRY` (the exercises' declarations, never
from the submission): its chapter is the leading number of the file's name (`01-alice.ipynb`,
`3_bob.ipynb`); a name without one gets the chapter whose registered functions it defines
(some of them, and only one chapter may match). From the code cells only these are kept,
parsed with `ast` (lines starting with `%` or `!` are dropped first; a cell that still does
not parse is skipped): top-level imports (except of `dimrig.exercises.solutions`), top-level
assignments, read by the functions, of names whose values make no calls, and every top-level
`def` (the registered functions and the reader's helpers; the last of a name wins), without its
decorators (a `def` whose defaults or annotations call or look anything up is dropped: Python
runs them as it defines the function). Other statements and printed output do not count.
"""

import ast
import re
from pathlib import Path

from ..exercises.registry import by_chapter

# chapter -> [(exercise id, the function the reader defines, its checker, its points)], from
# the exercises' own declarations (`dimrig.exercises.registry`)
REGISTRY = {
    chapter: [(e.id, e.function, e.checker.__name__, e.points) for e in exercises]
    for chapter, exercises in by_chapter().items()
}

SOLUTIONS = "dimrig.exercises.solutions"


class NotGradable(Exception):
    """A submission that gets one error row: unreadable, not a notebook, unknown chapter."""


def _cells(notebook):
    """The code cells' sources, magics and shell lines dropped."""
    if not isinstance(notebook, dict) or not isinstance(notebook.get("cells"), list):
        raise NotGradable("not a notebook (no list of cells)")
    for cell in notebook["cells"]:
        if not isinstance(cell, dict) or cell.get("cell_type") != "code":
            continue
        source = cell.get("source", "")
        source = "".join(source) if isinstance(source, list) else str(source)
        lines = [line for line in source.splitlines() if not line.lstrip().startswith(("%", "!"))]
        yield "\n".join(lines)


def _is_solutions(module):
    return module == SOLUTIONS or module.startswith(SOLUTIONS + ".")


def _keep_import(node):
    """The import without its aliases of the teacher's solutions, or None."""
    if isinstance(node, ast.Import):
        node.names = [a for a in node.names if not _is_solutions(a.name)]
    else:
        if node.level or _is_solutions(node.module or ""):
            return None
        if node.module == "dimrig.exercises":
            node.names = [a for a in node.names if a.name not in ("solutions", "*")]
    return node if node.names else None


def _calls_nothing(assignment):
    """Whether an assignment's value is constant: names, attributes, literals; no calls."""
    if getattr(assignment, "value", None) is None:
        return False
    allowed = (ast.Constant, ast.Name, ast.Attribute, ast.Subscript, ast.BinOp, ast.UnaryOp)
    allowed += (ast.Tuple, ast.List, ast.Dict, ast.Set, ast.Slice, ast.Load, ast.Store)
    allowed += (ast.operator, ast.unaryop)
    return all(isinstance(n, allowed) for n in ast.walk(assignment.value))


def extract(notebook, names):
    """(source of the kept statements, names of the functions defined, cells that did not
    parse) from a notebook given as a dict."""
    kept, defined, broken = [], set(), 0
    for source in _cells(notebook):
        try:
            tree = ast.parse(source)
        except (SyntaxError, ValueError):
            broken += 1
            continue
        for node in tree.body:
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                node = _keep_import(node)
            elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                node.decorator_list = []  # a definition runs nothing: helpers are kept too
                if not _defines_only(node):
                    continue  # its defaults or annotations would run code as it is defined
                if node.name in names:
                    defined.add(node.name)
            elif isinstance(node, (ast.Assign, ast.AnnAssign)):
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                if not all(isinstance(t, ast.Name) for t in targets) or not _calls_nothing(node):
                    continue
            else:
                continue
            if node is not None:
                kept.append(node)
    # only the constants the functions read, and the constants those read
    constants = [n for n in kept if isinstance(n, (ast.Assign, ast.AnnAssign))]
    reads = [{n.id for n in ast.walk(node) if isinstance(n, ast.Name)} for node in kept]
    used = set().union(*(r for node, r in zip(kept, reads, strict=True) if node not in constants))
    grown = True
    while grown:
        grown = False
        for node in constants:
            more = {n.id for n in ast.walk(node.value) if isinstance(n, ast.Name)}
            if _assigns(node) & used and not more <= used:
                used, grown = used | more, True
    kept = [n for n in kept if n not in constants or _assigns(n) & used]
    return "\n\n".join(ast.unparse(n) for n in kept) + "\n", defined, broken


def _defines_only(function):
    """Whether defining `function` runs nothing of the submission's: no call, and no
    attribute or subscript read, in its defaults or annotations (which Python evaluates when
    the `def` runs)."""
    arguments = function.args
    evaluated = [*arguments.defaults, *(d for d in arguments.kw_defaults if d is not None)]
    every = [*arguments.posonlyargs, *arguments.args, *arguments.kwonlyargs]
    every += [a for a in (arguments.vararg, arguments.kwarg) if a is not None]
    evaluated += [a.annotation for a in every if a.annotation is not None]
    evaluated += [function.returns] if function.returns is not None else []
    running = (ast.Call, ast.Attribute, ast.Subscript, ast.Lambda, ast.NamedExpr)
    return not any(isinstance(n, running) for e in evaluated for n in ast.walk(e))


def _assigns(node):
    targets = node.targets if isinstance(node, ast.Assign) else [node.target]
    return {t.id for t in targets}


def chapter_of(path, defined_names):
    """The submission's chapter: its file name's leading number, else the one chapter some of
    whose registered functions it defines."""
    match = re.match(r"(\d+)(?!\d)", Path(path).name)
    if match and int(match.group(1)) in REGISTRY:
        return int(match.group(1))
    fits = [
        chapter
        for chapter, entries in REGISTRY.items()
        if any(name in defined_names for _, name, _, _ in entries)
    ]
    if len(fits) == 1:
        return fits[0]
    if match:
        raise NotGradable(f"no checked exercises in chapter {match.group(1)}")
    raise NotGradable("unknown chapter: name the file NN-....ipynb after its chapter")
