"""Count what the house issue measures: dimension branches, wrap arithmetic, pair searches, sizes.

Run from the repository root::

    python benchmarks/count_architecture.py            # the table
    python benchmarks/count_architecture.py --list     # every branch and wrap site

What is counted (by walking each module's syntax tree, so comments and strings never count):

- a *dimension branch*: a comparison whose side names ``dim`` (``dim == 3``, ``p.dim != 2``),
  an ``isinstance`` test against ``Strip`` or ``Box``, and ``z is None`` / ``z is not None``
  (``z`` a name or an attribute) -- inside an ``if``, ``elif``, ternary, ``while``, boolean
  expression or ``assert`` alike;
- *wrap arithmetic*: a ``%`` or ``np.mod``/``np.fmod``/``np.remainder`` whose operand names a
  width (``width``, ``L``, ``.width``), or ``np.round``/``np.rint``/``np.floor`` of a quotient by
  one (``dx - L * np.round(dx / L)``): the minimum-image and wrap idioms;
- a *pair search*: a module that builds ``cKDTree``/``KDTree`` or calls ``query_pairs``,
  ``query_ball_point``, ``sparse_distance_matrix``;
- modules over 700 lines and functions over 120 lines (numba kernels, decorated with
  ``njit``/``jit``, listed apart).

The places where branches are allowed (the per-dimension spec, the domain, the CLI's argument
handling and the dimension-specific kernels) are listed in `ALLOWED`.
"""

from __future__ import annotations

import argparse
import ast
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "porepack"

#: Modules (relative to the package, as posix paths, or folder prefixes ending in "/") where
#: a dimension branch is by design.
ALLOWED: tuple[str, ...] = (
    "domain.py",
    "engines/native/dimensions.py",
    "cli/",
    "engines/native/disk_kernel.py",
    "engines/native/sphere_kernel/",
)
WIDTH_NAMES = {"width", "L", "side", "box", "period"}
TREE_NAMES = {"cKDTree", "KDTree"}
TREE_CALLS = {"query_pairs", "query_ball_point", "query_ball_tree", "sparse_distance_matrix"}
MODULE_LIMIT = 700
FUNCTION_LIMIT = 120


def _names(node: ast.AST) -> set[str]:
    """Every name and attribute name in ``node``."""
    out: set[str] = set()
    for sub in ast.walk(node):
        if isinstance(sub, ast.Name):
            out.add(sub.id)
        elif isinstance(sub, ast.Attribute):
            out.add(sub.attr)
    return out


def _is_z(node: ast.AST) -> bool:
    return (isinstance(node, ast.Name) and node.id == "z") or (
        isinstance(node, ast.Attribute) and node.attr == "z"
    )


def _dimension_branch(node: ast.AST) -> bool:
    if isinstance(node, ast.Compare):
        sides = [node.left, *node.comparators]
        if any(isinstance(op, ast.Is | ast.IsNot) for op in node.ops):
            return any(_is_z(s) for s in sides) and any(
                isinstance(s, ast.Constant) and s.value is None for s in sides
            )
        if all(
            isinstance(op, ast.Eq | ast.NotEq | ast.Lt | ast.Gt | ast.LtE | ast.GtE)
            for op in node.ops
        ):
            return any(
                (isinstance(s, ast.Name) and s.id == "dim")
                or (isinstance(s, ast.Attribute) and s.attr == "dim")
                for s in sides
            )
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id == "isinstance"
        and len(node.args) == 2
    ):
        return bool(_names(node.args[1]) & {"Strip", "Box"})
    return False


def _wrap_arithmetic(node: ast.AST) -> bool:
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mod):
        return bool(_names(node.right) & WIDTH_NAMES)
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
        name = node.func.attr
        if name in {"mod", "fmod", "remainder"} and len(node.args) == 2:
            return bool(_names(node.args[1]) & WIDTH_NAMES)
        if name in {"round", "rint", "floor"} and node.args:
            arg = node.args[0]
            return (
                isinstance(arg, ast.BinOp)
                and isinstance(arg.op, ast.Div)
                and bool(_names(arg.right) & WIDTH_NAMES)
            )
    return False


def _pair_search(node: ast.AST) -> bool:
    if isinstance(node, ast.Call):
        f = node.func
        name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else ""
        return name in TREE_NAMES or name in TREE_CALLS
    return False


def _is_kernel(fn: ast.FunctionDef) -> bool:
    for deco in fn.decorator_list:
        target = deco.func if isinstance(deco, ast.Call) else deco
        if _names(target) & {"njit", "jit", "vectorize"}:
            return True
    return False


def _allowed(rel: str) -> bool:
    return any(rel == a or (a.endswith("/") and rel.startswith(a)) for a in ALLOWED)


def count(root: Path = ROOT) -> dict[str, object]:
    """The counts of the package under ``root``."""
    branches: list[tuple[str, int]] = []
    wraps: list[tuple[str, int]] = []
    searches: Counter[str] = Counter()
    long_modules: list[tuple[str, int]] = []
    long_functions: list[tuple[str, str, int]] = []
    long_kernels: list[tuple[str, str, int]] = []
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        text = path.read_text()
        lines = text.count("\n") + 1
        if lines > MODULE_LIMIT:
            long_modules.append((rel, lines))
        tree = ast.parse(text)
        for node in ast.walk(tree):
            if _dimension_branch(node):
                branches.append((rel, node.lineno))
            if _wrap_arithmetic(node):
                wraps.append((rel, node.lineno))
            if _pair_search(node):
                searches[rel] += 1
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                length = (node.end_lineno or node.lineno) - node.lineno + 1
                if length > FUNCTION_LIMIT:
                    row = (rel, node.name, length)
                    (long_kernels if _is_kernel(node) else long_functions).append(row)
    return {
        "branches": branches,
        "outside": [b for b in branches if not _allowed(b[0])],
        "wraps": wraps,
        "searches": dict(searches),
        "long_modules": long_modules,
        "long_functions": long_functions,
        "long_kernels": long_kernels,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--list", action="store_true", help="list every site")
    args = parser.parse_args(argv)
    c = count()
    branches, outside, wraps = c["branches"], c["outside"], c["wraps"]
    assert isinstance(branches, list) and isinstance(outside, list) and isinstance(wraps, list)
    per_module = Counter(rel for rel, _ in branches)
    print(
        f"dimension branches: {len(branches)} in {len(per_module)} modules "
        f"({len(outside)} outside the allowed places)"
    )
    wrap_modules = sorted({rel for rel, _ in wraps})
    print(f"wrap / minimum-image arithmetic: {len(wraps)} sites in {wrap_modules}")
    print(f"pair-search modules: {c['searches']}")
    print(f"modules over {MODULE_LIMIT} lines: {c['long_modules']}")
    print(f"functions over {FUNCTION_LIMIT} lines: {c['long_functions']}")
    print(f"numba kernels over {FUNCTION_LIMIT} lines: {c['long_kernels']}")
    if args.list:
        for rel, n in per_module.most_common():
            print(f"  {n:3d}  {rel}")
        for rel, line in outside:
            print(f"  branch  {rel}:{line}")
        for rel, line in wraps:
            print(f"  wrap    {rel}:{line}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
