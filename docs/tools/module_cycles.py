#!/usr/bin/env python3
"""The import cycles between granlift's modules (issue 26, milestone 5), from `crate::` paths.

    python3 docs/tools/module_cycles.py [DEPTH]

Every non-test `crate::a::b::...` reference in the code of a file in src/ (comments and doc
links are not dependencies and are skipped) is an edge from the file's module
to the referenced module, both cut to DEPTH path components (default 2: `systems::contact`,
`app::sweep`); edges within one module or to a parent or child are ignored. Prints each
strongly connected component of more than one module: an import cycle to break. No output:
no cycles at that depth.
"""
import collections
import os
import re
import sys

DEPTH = int(sys.argv[1]) if len(sys.argv) > 1 else 2


def module_of(path):
    p = path[len("src/"):-3].split("/")
    if p[-1] in ("mod", "lib", "main"):
        p = p[:-1]
    return p


def key(p):
    return "::".join(p[:DEPTH])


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
        for ref in re.findall(r"crate::((?:[a-z_0-9]+::)*[a-z_0-9]+)", text):
            b = key(ref.split("::"))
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
