#!/usr/bin/env python3
"""Checks the include graph of bis's sources against the layer table.

The table is the one under "## Layers" in docs/ARCHITECTURE.md: one row per
folder with its layer number and the folders it may include. This script
reads every tracked C/C++ source, resolves each `#include "..."` to the
tracked file it names, and reports, one line each with file:line:

- an include of a folder that the including folder's row does not list;
- an include that resolves to no tracked file (a typo, or a generated
  header the script does not know);
- a file in a folder that has no row;
- a row that lists a folder of an equal or higher layer, or one the table
  does not have (so the table itself cannot describe a cycle);
- a cycle of components inside one folder, a component being the files of
  one stem (foo.h with foo.cc is one component).

Exit 0 when the graph fits, 1 otherwise. `--graph` prints the folder edges
found, with their counts, to help in revising the table.

Usage: check_include_layers.py [--graph] [SOURCE_DIR]
"""

import os
import re
import subprocess
import sys
from collections import defaultdict

SOURCE_SUFFIXES = (".h", ".hpp", ".c", ".cc", ".cpp")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
# Where a quoted include is looked up after the including file's folder:
# the include directories the build gives its targets.
ROOTS = ("platform/src", "platform/include", "plugins", "tests")
# A tree that breaks the table on purpose (check_include_layers_test.py).
EXCLUDED = ("tests/fixtures/layers/",)
# Headers the build generates, with the tracked file each comes from.
GENERATED = (
    (re.compile(r"^bis/(\w+)\.pb\.h$"), "proto/bis/{0}.proto"),
    (re.compile(r"^results/build_info\.h$"), "platform/src/results/build_info.h.in"),
)


def tracked_files(root):
    """Paths (relative, '/'-separated) of the tracked files under root."""
    if os.path.isdir(os.path.join(root, ".git")) or os.path.isfile(
            os.path.join(root, ".git")):
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"],
                             check=True, capture_output=True).stdout
        return [p for p in out.decode().split("\0") if p]
    files = []
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames
                       if not d.startswith(("build", ".")) and
                       d != "node_modules"]
        for f in filenames:
            files.append(os.path.relpath(os.path.join(dirpath, f), root)
                         .replace(os.sep, "/"))
    return files


class OnDisk:
    """Membership test for files that exist under root, tracked or not."""

    def __init__(self, root):
        self.root = root

    def __contains__(self, path):
        return os.path.isfile(os.path.join(self.root, path))


def folder_of(path):
    """The layer table's folder for a file: platform/src/<part>,
    platform/include/bis, platform/tools, plugins/<kind>/<name>,
    python/<part>, examples/<name>, proto/bis, or the top folder."""
    parts = path.split("/")
    if parts[0] == "platform" and len(parts) > 3:
        return "/".join(parts[:3])
    if parts[0] == "platform" and len(parts) == 3:
        return "/".join(parts[:2])
    if parts[0] == "plugins" and len(parts) > 3:
        return "/".join(parts[:3])
    if parts[0] in ("python", "examples", "proto") and len(parts) > 2:
        return "/".join(parts[:2])
    return parts[0]


def component_of(path):
    """A file's component: its path without the suffix."""
    return os.path.splitext(path)[0]


def read_table(doc_path):
    """The layer table: {pattern: (layer, [allowed patterns], line)}."""
    rows = {}
    with open(doc_path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    in_section = False
    for number, line in enumerate(lines, 1):
        if line.startswith("## "):
            in_section = line.strip() == "## Layers"
            continue
        if not in_section or not line.startswith("|"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not cells[0].isdigit():
            continue  # the header and its rule
        folders = re.findall(r"`([^`]+)`", cells[1])
        allowed = re.findall(r"`([^`]+)`", cells[2])
        for folder in folders:
            rows[folder] = (int(cells[0]), allowed, number)
    return rows


def row_for(folder, rows):
    """The row that governs `folder`: its own, else a `prefix/*` row."""
    if folder in rows:
        return folder
    parent = folder.rsplit("/", 1)[0]
    if parent != folder and parent + "/*" in rows:
        return parent + "/*"
    return None


def allows(allowed, target):
    for a in allowed:
        if a == "*" or a == target:
            return True
        if a.endswith("/*") and target.startswith(a[:-1]):
            return True
    return False


def resolve(include, including, tracked):
    """The tracked file that `#include "include"` in `including` names."""
    own = os.path.normpath(
        os.path.join(os.path.dirname(including), include)).replace(os.sep, "/")
    if own in tracked:
        return own
    for root in ROOTS:
        candidate = root + "/" + include
        if candidate in tracked:
            return candidate
    for pattern, source in GENERATED:
        m = pattern.match(include)
        if m and source.format(*m.groups()) in tracked:
            return source.format(*m.groups())
    return None


def cycles(edges):
    """Strongly connected components with more than one node (Tarjan)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            scc = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                scc.append(w)
                if w == v:
                    break
            if len(scc) > 1:
                out.append(sorted(scc))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def main(argv):
    show_graph = "--graph" in argv
    args = [a for a in argv if a != "--graph"]
    root = os.path.abspath(args[0] if args else
                           os.path.join(os.path.dirname(__file__), ".."))
    doc = os.path.join(root, "docs", "ARCHITECTURE.md")
    rows = read_table(doc)
    problems = []
    if not rows:
        print(f"{doc}: no layer table under '## Layers'")
        return 1

    # The table itself: every listed folder exists as a row, lower down.
    for folder, (layer, allowed, line) in sorted(rows.items()):
        for a in allowed:
            if a == "*":
                continue
            # A `prefix/*` entry stands for every row under the prefix.
            targets = ([r for r in rows if r.startswith(a[:-1])]
                       if a.endswith("/*") else [a] if a in rows else [])
            if not targets:
                problems.append(f"docs/ARCHITECTURE.md:{line}: {folder} may "
                                f"include {a}, which has no row")
            for target in targets:
                if rows[target][0] >= layer:
                    problems.append(
                        f"docs/ARCHITECTURE.md:{line}: {folder} (layer "
                        f"{layer}) may include {target} (layer "
                        f"{rows[target][0]}): a row may list only lower "
                        "layers")

    tracked = set(tracked_files(root))
    sources = sorted(p for p in tracked if p.endswith(SOURCE_SUFFIXES) and
                     not p.startswith(EXCLUDED))
    graph = defaultdict(int)
    component_edges = defaultdict(lambda: defaultdict(list))
    unlisted = set()
    for path in sources:
        folder = folder_of(path)
        row = row_for(folder, rows)
        if row is None and folder not in unlisted:
            unlisted.add(folder)
            problems.append(f"{path}: folder {folder} has no row in the "
                            "layer table (docs/ARCHITECTURE.md)")
        try:
            with open(os.path.join(root, path), encoding="utf-8") as f:
                text = f.read().split("\n")
        except (OSError, UnicodeDecodeError) as e:
            problems.append(f"{path}: cannot read: {e}")
            continue
        for number, line in enumerate(text, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = resolve(m.group(1), path, tracked)
            if target is None:
                untracked = resolve(m.group(1), path, OnDisk(root))
                problems.append(
                    f"{path}:{number}: #include \"{m.group(1)}\" names no "
                    "tracked file" +
                    (f" ({untracked} exists: not added to git?)"
                     if untracked else ""))
                continue
            to = folder_of(target)
            if to == folder:
                if component_of(target) != component_of(path):
                    component_edges[folder][component_of(path)].append(
                        (component_of(target), f"{path}:{number}"))
                continue
            graph[(folder, to)] += 1
            if row is not None and not allows(rows[row][1], to):
                problems.append(
                    f"{path}:{number}: {folder} includes {target} ({to}), "
                    f"which its row (layer {rows[row][0]}) does not list")

    for folder, edges in sorted(component_edges.items()):
        plain = {c: {t for t, _ in targets} for c, targets in edges.items()}
        for scc in cycles(plain):
            members = set(scc)
            where = [f"{site} -> {t}" for c in scc for t, site in edges[c]
                     if t in members]
            problems.append(f"{folder}: component cycle "
                            f"{' <-> '.join(os.path.basename(c) for c in scc)}"
                            f" ({'; '.join(where)})")

    if show_graph:
        for (a, b), n in sorted(graph.items()):
            print(f"{n:4d} {a} -> {b}")
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} problem(s) against the layer table")
        return 1
    print(f"{len(sources)} sources fit the layer table")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
