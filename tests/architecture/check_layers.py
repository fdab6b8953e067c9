#!/usr/bin/env python3
"""Checks the include rules and the library graph against the map in docs/architecture.md.

The map's module table (the first markdown table under "## Modules") gives, per module, its
folder, its CMake libraries and the modules it may include. This script checks that
  1. every `#include "X/..."` of a module's C++ files names the module itself or one it may
     include (a bare `#include "name.h"` is a file of the same folder or the shader registry);
  2. every link between the project's libraries (target_link_libraries in the CMakeLists.txt
     files) goes to a library of an allowed module, and the library graph has no cycle;
  3. every library of the project appears in the map, and every folder the map names exists.
It prints each violation with its file and line and exits 1 if there is any.

usage: check_layers.py [SOURCE_DIR]      check the tree (default: the repository of this script)
       check_layers.py --self-test       show that a tree which breaks each rule is caught
"""
import pathlib
import re
import shutil
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
LINK = re.compile(r'target_link_libraries\(\s*([\w:-]+)(.*?)\)', re.S)
LIBRARY = re.compile(r'(?:add_(?:library|executable)|pybind11_add_module)\(\s*([\w-]+)')
BUILD_SETTINGS = {"vmls_warnings"}  # an interface target of compiler flags, not a module's code


def parse_map(doc):
    """The module table of docs/architecture.md: {module: (folder, [libraries], {allowed})}."""
    text = doc.read_text()
    section = text.split("## Modules", 1)
    if len(section) < 2:
        sys.exit(f"{doc}: no '## Modules' section")
    rows = []
    for line in section[1].splitlines():
        if line.startswith("|"):
            rows.append([c.strip() for c in line.strip().strip("|").split("|")])
        elif rows:
            break
    if len(rows) < 3:
        sys.exit(f"{doc}: the '## Modules' section has no table")
    header = [h.lower() for h in rows[0]]
    try:
        cm, cf, cl, ca = (header.index(k) for k in ("module", "folder", "libraries", "may include"))
    except ValueError:
        sys.exit(f"{doc}: the module table needs the columns module, folder, libraries, may include")
    modules = {}
    for row in rows[2:]:
        name = row[cm].strip("`* ")
        folder = row[cf].strip("` ").rstrip("/")
        libs = re.findall(r"[\w-]+", row[cl].replace("`", "")) if row[cl] not in ("—", "-", "") else []
        allowed = set(re.findall(r"[\w-]+", row[ca].replace("`", ""))) - {"everything"}
        everything = "everything" in row[ca]
        modules[name] = (folder, libs, allowed, everything)
    return modules


def module_of_path(modules, rel):
    """The module whose folder holds the file `rel` (longest folder first)."""
    best = None
    for name, (folder, *_rest) in modules.items():
        if rel == folder or rel.startswith(folder + "/"):
            if best is None or len(folder) > len(modules[best][0]):
                best = name
    return best


def include_prefixes(modules):
    """{include prefix: module}: the first folder component after an include root."""
    out = {}
    for name, (folder, *_rest) in modules.items():
        out[pathlib.PurePosixPath(folder).name] = name
    return out


def check(root):
    root = pathlib.Path(root).resolve()
    doc = root / "docs" / "architecture.md"
    modules = parse_map(doc)
    prefixes = include_prefixes(modules)
    problems = []

    for name, (folder, *_rest) in modules.items():
        if not (root / folder).is_dir():
            problems.append(f"{doc}: module {name}: folder {folder}/ does not exist")

    # 1. Includes.
    checked = 0
    for name, (folder, _libs, allowed, everything) in modules.items():
        if everything or not (root / folder).is_dir():
            continue
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".h", ".cpp", ".hpp"):
                continue
            rel = path.relative_to(root).as_posix()
            if module_of_path(modules, rel) != name:
                continue  # a nested module's file
            checked += 1
            for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m or "/" not in m.group(1):
                    continue
                target = prefixes.get(m.group(1).split("/", 1)[0])
                if target is None or target == name or target in allowed:
                    continue
                problems.append(f"{rel}:{n}: {name} includes \"{m.group(1)}\" of module "
                                f"{target}, which docs/architecture.md does not allow "
                                f"({name} may include: {', '.join(sorted(allowed)) or 'nothing'})")

    # 2. and 3. The library graph.
    owner = {}
    for name, (_folder, libs, *_rest) in modules.items():
        for lib in libs:
            owner[lib] = name
    edges = {}
    for cmake in sorted(root.rglob("CMakeLists.txt")):
        rel = cmake.relative_to(root).as_posix()
        if rel.startswith(("build", "out/", "tests/")) and not rel.startswith("tests/support"):
            continue
        text = re.sub(r"#[^\n]*", "", cmake.read_text())
        for m in LIBRARY.finditer(text):
            lib = m.group(1)
            if lib.startswith("vmls") and lib not in owner and lib not in BUILD_SETTINGS:
                problems.append(f"{rel}: library {lib} is not in the module table of "
                                f"docs/architecture.md")
        for m in LINK.finditer(text):
            lib = m.group(1)
            deps = [d for d in re.findall(r"[\w:-]+", m.group(2))
                    if d.startswith("vmls") and d not in BUILD_SETTINGS]
            edges.setdefault(lib, set()).update(deps)
            a = owner.get(lib)
            for d in deps:
                b = owner.get(d)
                if a is None or b is None or a == b:
                    continue
                if b not in modules[a][2] and not modules[a][3]:
                    problems.append(f"{rel}: {lib} ({a}) links {d} ({b}), which "
                                    f"docs/architecture.md does not allow")
    # Cycles (depth-first search over the library graph).
    state = {}

    def visit(lib, stack):
        state[lib] = 1
        for d in sorted(edges.get(lib, ())):
            if state.get(d) == 1:
                cycle = stack[stack.index(d):] + [d] if d in stack else [lib, d]
                problems.append("library cycle: " + " -> ".join(cycle))
            elif state.get(d) is None:
                visit(d, stack + [d])
        state[lib] = 2

    for lib in sorted(edges):
        if state.get(lib) is None:
            visit(lib, [lib])

    for p in problems:
        print(p)
    libs = len(owner)
    print(f"architecture: {checked} files and {sum(len(v) for v in edges.values())} library links "
          f"of {len(modules)} modules ({libs} libraries) checked, {len(problems)} problem(s)")
    return 1 if problems else 0


def self_test():
    """Copies the map and a minimal tree, breaks one rule at a time and expects each caught."""
    here = pathlib.Path(__file__).resolve().parents[2]
    failures = 0
    cases = {
        "include": lambda t: (t / "src/render/bad.cpp").write_text('#include "reference/x.h"\n'),
        "link": lambda t: (t / "src/gpu/CMakeLists.txt").write_text(
            "add_library(vmls_gpu STATIC a.cpp)\ntarget_link_libraries(vmls_gpu PUBLIC vmls_volume)\n"),
        "cycle": lambda t: (t / "src/view/CMakeLists.txt").write_text(
            "add_library(vmls_view STATIC a.cpp)\ntarget_link_libraries(vmls_view PUBLIC vmls_view_session)\n"
            "add_library(vmls_view_session STATIC b.cpp)\n"
            "target_link_libraries(vmls_view_session PUBLIC vmls_view)\n"),
        "unlisted library": lambda t: (t / "src/io/CMakeLists.txt").write_text(
            "add_library(vmls_mystery STATIC a.cpp)\n"),
    }
    modules = parse_map(here / "docs" / "architecture.md")
    # Each case: a copy of the map over empty module folders, broken by one rule (or not at all,
    # which must pass).
    cases["nothing"] = lambda t: None
    for what, breaker in cases.items():
        with tempfile.TemporaryDirectory() as tmp:
            t = pathlib.Path(tmp)
            (t / "docs").mkdir()
            shutil.copy(here / "docs" / "architecture.md", t / "docs" / "architecture.md")
            for folder, *_rest in modules.values():
                (t / folder).mkdir(parents=True, exist_ok=True)
            breaker(t)
            clean = what == "nothing"
            print(f"-- self-test: {'a clean tree' if clean else f'a tree with a bad {what}'}:")
            if (check(t) == 0) != clean:
                print(f"self-test FAILED: {'a clean tree was refused' if clean else f'a bad {what} was not caught'}")
                failures += 1
    print("self-test", "failed" if failures else "passed: every broken rule was caught")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--self-test":
        sys.exit(self_test())
    sys.exit(check(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2]))
