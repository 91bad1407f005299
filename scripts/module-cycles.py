#!/usr/bin/env python3
"""Finds import cycles between the modules of each crate in crates/ and src/.

Two sibling modules (children of the same parent) depend on each other when a file in one
subtree names a path in the other (`use crate::a::b`, `super::b`, `crate::a::b::X` in code).
Such a cycle means neither can be understood, tested or moved without the other; the crate
graph keeps the layers apart, this keeps the modules inside a layer acyclic. Exits 1 and
prints each cycle when one exists.

Comments and test modules (everything from a file's first `#[cfg(test)]` on: this code base
keeps them at the end of a file) are left out, since a test may use what it likes. Binaries
(`src/bin/`) are leaves and are left out too.
"""
import re
import sys
from pathlib import Path

PATH = re.compile(r"\b(crate|super|self)((?:::[a-z_][a-z0-9_]*)+)")


def module_of(root: Path, file: Path) -> tuple:
    parts = list(file.relative_to(root).with_suffix("").parts)
    if parts[-1] in ("mod", "lib", "main"):
        parts = parts[:-1]
    return tuple(parts)


def strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return "\n".join(line.split("//", 1)[0] for line in text.splitlines())


def targets(module: tuple, text: str):
    """Absolute module paths (tuples) named in `text` by a file of `module`."""
    # `use a::{b, c::d}` groups: expand one level of braces into separate paths.
    expanded = re.sub(
        r"((?:crate|super|self)(?:::[a-z_][a-z0-9_]*)*)::\{([^{}]*)\}",
        lambda m: " ".join(f"{m.group(1)}::{item.strip()}" for item in m.group(2).split(",")),
        text,
    )
    for anchor, rest in PATH.findall(expanded):
        names = rest.strip(":").split("::")
        if anchor == "crate":
            base = ()
        elif anchor == "self":
            base = module
        else:
            base = module[:-1]
            while names and names[0] == "super":
                base, names = base[:-1], names[1:]
        yield base + tuple(names)


def cycles(src: Path):
    files = [f for f in src.rglob("*.rs") if "bin" not in f.relative_to(src).parts]
    modules = {module_of(src, f) for f in files}
    edges = {}
    for f in files:
        module = module_of(src, f)
        text = strip_comments(f.read_text())
        text = text.split("#[cfg(test)]", 1)[0]
        for target in targets(module, text):
            # the longest known module prefix of the target
            while target and target not in modules:
                target = target[:-1]
            # the sibling subtrees of the two modules' common parent
            common = 0
            while common < min(len(module), len(target)) and module[common] == target[common]:
                common += 1
            if common == len(module) or common == len(target):
                continue  # an ancestor or descendant: not a sibling dependency
            a, b = module[: common + 1], target[: common + 1]
            edges.setdefault(a, set()).add(b)
    return strongly_connected(edges)


def strongly_connected(edges: dict) -> list:
    """The components of more than one module (Tarjan's algorithm), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def main() -> int:
    roots = [Path(p) for p in sys.argv[1:]] or [*Path("crates").glob("*/src"), Path("src")]
    bad = 0
    for root in roots:
        for component in cycles(root):
            print(f"{root}: " + " <-> ".join("::".join(m) for m in component))
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
