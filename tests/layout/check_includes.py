#!/usr/bin/env python3
"""The layering the README promises, read off the #include lines:
- a stage never includes pipeline/ or cache/ (nor bench/);
- the stages depend on each other without a cycle;
- no two modules (a header and its source, or a lone file) include each other, directly or
  through others.
Prints each violation and exits 1 when there is one."""
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else '.'
include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
folders = ['stages', 'pipeline', 'cache', 'bench']


def files():
    for folder in folders:
        for base, _, names in os.walk(os.path.join(root, folder)):
            for name in names:
                if name.endswith(('.cpp', '.hpp')):
                    yield os.path.relpath(os.path.join(base, name), root)


def resolve(source, target):
    """The repository path an include names: stages/ and the repository root are include roots,
    and a file's own folder."""
    for candidate in (os.path.join(os.path.dirname(source), target), os.path.join('stages', target), target):
        if os.path.exists(os.path.join(root, candidate)):
            return os.path.normpath(candidate)
    return None


def module(path):
    return os.path.splitext(path)[0]


problems = []
module_edges = {}
stage_edges = {}
for path in sorted(files()):
    text = open(os.path.join(root, path), encoding='utf-8').read()
    for target in include.findall(text):
        resolved = resolve(path, target)
        if resolved is None:
            continue
        if path.startswith('stages/') and resolved.split('/')[0] in ('pipeline', 'cache', 'bench'):
            problems.append(f'{path} includes {resolved}: a stage never sees {resolved.split("/")[0]}/')
        a, b = module(path), module(resolved)
        if a != b:
            module_edges.setdefault(a, set()).add(b)
        if path.startswith('stages/') and resolved.startswith('stages/'):
            sa, sb = path.split('/')[1], resolved.split('/')[1]
            if sa != sb:
                stage_edges.setdefault(sa, set()).add(sb)


def cycles(edges):
    """Strongly connected components with more than one node (Tarjan)."""
    index, low, stack, on, found, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    sys.setrecursionlimit(10000)
    for v in sorted(set(edges) | {w for ws in edges.values() for w in ws}):
        if v not in index:
            visit(v)
    return found


for component in cycles(stage_edges):
    problems.append('stages depend on each other in a cycle: ' + ' <-> '.join(component))
for component in cycles(module_edges):
    problems.append('files include each other in a cycle: ' + ' <-> '.join(component))
for p in problems:
    print(p)
print(f'{len(module_edges)} modules checked, {len(problems)} problems')
sys.exit(1 if problems else 0)
