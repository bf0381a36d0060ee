#!/usr/bin/env python3
"""The import cycles between granlift's modules (issue 26, milestone 5), from `crate::` paths.

    python3 docs/tools/module_cycles.py [DEPTH] [--layers]

Every non-test `crate::a::b::...` reference in the code of a file in src/ (`use` trees expanded) (comments and doc
links are not dependencies and are skipped) is an edge from the file's module
to the referenced module, both cut to DEPTH path components (default 2: `sim::schedule`,
`app::sweep`); edges within one module or to a parent or child are ignored. Prints each
strongly connected component of more than one module: an import cycle to break. No output:
no cycles at that depth. With `--layers` and no cycle, it also prints the modules in layers:
layer 0 imports no other module, and a module's layer is one more than the highest layer it
imports (docs/architecture.md, "What may depend on what").
"""
import collections
import os
import re
import sys

ARGS = [a for a in sys.argv[1:] if not a.startswith("--")]
DEPTH = int(ARGS[0]) if ARGS else 2
LAYERS = "--layers" in sys.argv[1:]


def module_of(path):
    p = path[len("src/"):-3].split("/")
    if p[-1] in ("mod", "lib", "main"):
        p = p[:-1]
    return p


def key(p):
    return "::".join(p[:DEPTH])


def expand(tree):
    """The paths of a use tree: `a::{b, c::{d, e as f}, self}` -> a::b, a::c::d, a::c::e, a."""
    tree = tree.strip()
    if "{" not in tree:
        return [tree.split(" as ")[0].strip()]
    head, rest = tree.split("{", 1)
    body = rest[: rest.rindex("}")]
    parts, depth, cur = [], 0, ""
    for ch in body:
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
            continue
        depth += ch == "{"
        depth -= ch == "}"
        cur += ch
    parts.append(cur)
    head = head.rstrip(":")
    out = []
    for part in filter(str.strip, parts):
        for q in expand(part):
            out.append(head if q == "self" else head + "::" + q)
    return out


def references(text):
    """Every `crate::` path of the code: use trees expanded, then the inline paths."""
    refs = []
    for tree in re.findall(r"\buse\s+crate::([^;]*);", text, flags=re.S):
        refs.extend(expand(" ".join(tree.split())))
    rest = re.sub(r"\buse\s+crate::[^;]*;", "", text, flags=re.S)
    refs.extend(re.findall(r"crate::((?:[a-z_0-9]+::)*[a-z_0-9]+)", rest))
    return refs


# the modules that exist (every file and folder of src/), so that a reference to an item,
# `crate::state::State`, counts as one to its module, `state`
MODULES = set()
for root, _, files in os.walk("src"):
    for f in files:
        if f.endswith(".rs"):
            p = module_of(os.path.join(root, f))
            for k in range(1, len(p) + 1):
                MODULES.add(tuple(p[:k]))


def module_path(ref):
    """The longest prefix of a `crate::` path that is a module."""
    p = ref.split("::")
    for k in range(len(p), 0, -1):
        if tuple(p[:k]) in MODULES:
            return p[:k]
    return p[:1]


graph = collections.defaultdict(set)
for root, _, files in os.walk("src"):
    for f in files:
        if not f.endswith(".rs"):
            continue
        path = os.path.join(root, f)
        a = key(module_of(path))
        text = open(path).read().split("#[cfg(test)]")[0]
        # code only: drop // comments (doc comments included) and string literals
        text = re.sub(r'"(?:[^"\\]|\\.)*"', '""', text)
        text = "\n".join(line.split("//")[0] for line in text.splitlines())
        for ref in references(text):
            b = key(module_path(ref))
            if a != b and not b.startswith(a + "::") and not a.startswith(b + "::"):
                graph[a].add(b)

sys.setrecursionlimit(10000)
index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]


def strong(v):
    index[v] = low[v] = counter[0]
    counter[0] += 1
    stack.append(v)
    on.add(v)
    for w in graph.get(v, ()):
        if w not in index:
            strong(w)
            low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop()
            on.discard(w)
            comp.append(w)
            if w == v:
                break
        if len(comp) > 1:
            out.append(sorted(comp))


for v in list(graph):
    if v not in index:
        strong(v)
for c in out:
    print(f"cycle of {len(c)} modules: " + ", ".join(c))

if LAYERS and not out:
    nodes = set(graph) | {b for bs in graph.values() for b in bs}
    layer = {}

    def level(v):
        if v not in layer:
            layer[v] = 1 + max((level(w) for w in graph.get(v, ())), default=-1)
        return layer[v]

    for v in nodes:
        level(v)
    for k in range(max(layer.values(), default=-1) + 1):
        print(f"layer {k}: " + ", ".join(sorted(v or "(crate root)" for v in nodes if layer[v] == k)))
