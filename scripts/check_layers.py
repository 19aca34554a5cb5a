#!/usr/bin/env python3
"""The Jetson tier's dependency rules (ARCHITECTURE.md section 2), checked on includes and links.

A folder under jetson/ may depend only on folders before it in this order:
  common -> interfaces -> perception, control -> comms, drivers -> truck -> sim -> apps
perception and control never on each other; comms and drivers never on each other. interfaces
and control include no OpenCV, DDS or libserialport; perception no DDS or libserialport; comms
talks to a ByteStream, never to libserialport. cyclops-center links no OpenCV, perception or truck
library, even indirectly. A module's own tests (test/ folders, *_test and bench_* targets) may
also use the simulator as a fixture: it renders their images and scans. Vector code sits in a CPU
family's files: only *_x86.cpp and *_neon.cpp (and headers named *_x86.hpp or *_neon.hpp, which
only they include) include intrinsics or build functions for other instruction sets, and no
other header names an instruction set in code.

  usage: check_layers.py <repo> [<build dir with deps.dot from cmake --graphviz>]
Prints every broken rule with the file and line (or the two targets) and exits 1 if any.
"""

import pathlib
import re
import sys

RANK = {"common": 0, "interfaces": 1, "perception": 2, "control": 2, "comms": 3, "drivers": 3,
        "truck": 4, "sim": 5, "apps": 6}
# Headers a layer must not include, by prefix, and why.
FORBIDDEN_HEADERS = {
    "interfaces": [("opencv2/", "OpenCV"), ("dds/", "DDS"), ("libserialport", "libserialport")],
    "control": [("opencv2/", "OpenCV"), ("libserialport", "libserialport"), ("dds/", "DDS")],
    "comms": [("libserialport", "libserialport: comms talks to a ByteStream")],
    "perception": [("libserialport", "libserialport"), ("dds/", "DDS")],
}
# Libraries a program must not pull in, even indirectly.
FORBIDDEN_CLOSURE = {
    "cyclops-center": [r"^opencv_", r"^cyclops_perception", r"^cyclops_truck"],
}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')
# What only a CPU family's files may hold: intrinsics headers, target attributes, ISA macros.
FAMILY_ONLY = re.compile(r'#\s*include\s*<(\w*intrin|arm_neon|arm_sve)\.h>|__attribute__\s*\(\(\s*target|'
                         r'target_clones|#\s*pragma\s+GCC\s+target|'
                         r'__(x86_64|AVX\w*|SSE\w*|ARM_NEON|aarch64)__|\b_?_?m(128|256|512)\w*\b')
FAMILY_FILE = re.compile(r'_(x86|neon)\.(cpp|hpp)$')


def layer_of(path: pathlib.Path, jetson: pathlib.Path):
    try:
        rel = path.relative_to(jetson)
    except ValueError:
        return None
    return rel.parts[0] if rel.parts and rel.parts[0] in RANK else None


def is_test(path: pathlib.Path) -> bool:
    return "test" in path.parts or path.name.startswith("bench_")


def allowed(src: str, dst: str, test: bool) -> bool:
    if src == dst:
        return True
    if test and dst == "sim":
        return True
    return RANK[dst] < RANK[src]


def header_layers(jetson: pathlib.Path):
    """Maps "cyclops/<...>.hpp" to the layer whose include/ folder holds it."""
    owners = {}
    for header in jetson.rglob("include/cyclops/**/*.hpp"):
        rel = header.as_posix().split("/include/", 1)[1]
        owners[rel] = layer_of(header, jetson)
    return owners


def check_includes(repo: pathlib.Path, problems: list):
    jetson = repo / "jetson"
    owners = header_layers(jetson)
    for source in sorted(list(jetson.rglob("*.hpp")) + list(jetson.rglob("*.cpp"))):
        src = layer_of(source, jetson)
        if src is None:
            continue
        for number, line in enumerate(source.read_text(encoding="utf-8").splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            name = match.group(1)
            where = f"{source.relative_to(repo)}:{number}"
            for prefix, why in FORBIDDEN_HEADERS.get(src, []):
                if name.startswith(prefix):
                    problems.append(f"{where}: {src} includes {name} ({why} is not allowed in {src})")
            dst = owners.get(name)
            if dst is None and not name.startswith("cyclops/"):
                local = source.parent / name
                dst = layer_of(local.resolve(), jetson.resolve()) if local.exists() else None
            if dst is not None and not allowed(src, dst, is_test(source)):
                problems.append(f"{where}: {src} includes {name} from {dst}")


def check_vector_code(repo: pathlib.Path, problems: list):
    jetson = repo / "jetson"
    for source in sorted(jetson.rglob("*")):
        if source.suffix not in (".cpp", ".hpp", ".inc") or FAMILY_FILE.search(source.name):
            continue
        if is_test(source) and source.suffix == ".cpp":
            continue  # a test may name the paths it checks
        for number, line in enumerate(source.read_text(encoding="utf-8").splitlines(), 1):
            code = line.split("//", 1)[0]
            if FAMILY_ONLY.search(code):
                problems.append(f"{source.relative_to(repo)}:{number}: vector code outside a "
                                f"CPU family's file (*_x86.cpp, *_neon.cpp)")


def target_layers(repo: pathlib.Path):
    """Maps each target to the layer whose CMakeLists.txt defines it, and whether it is a test."""
    jetson = repo / "jetson"
    targets = {}
    define = re.compile(r"(add_library|add_executable|cyclops_add_gtest)\(\s*([A-Za-z0-9_.+-]+)")
    for lists in jetson.rglob("CMakeLists.txt"):
        src = layer_of(lists, jetson)
        text = lists.read_text(encoding="utf-8")
        for kind, name in define.findall(text):
            test = kind == "cyclops_add_gtest" or name.endswith("_test") or name.startswith("bench_")
            targets[name] = (src, test, lists.relative_to(repo))
    return targets


def check_links(repo: pathlib.Path, dot: pathlib.Path, problems: list):
    labels, edges = {}, {}
    for line in dot.read_text(encoding="utf-8").splitlines():
        node = re.match(r'\s*"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)"', line)
        if node:
            labels[node.group(1)] = node.group(2).split("\\n")[0]
            continue
        edge = re.match(r'\s*"(node\d+)"\s*->\s*"(node\d+)"', line)
        if edge:
            edges.setdefault(edge.group(1), set()).add(edge.group(2))
    graph = {labels[a]: {labels[b] for b in bs} for a, bs in edges.items()}
    targets = target_layers(repo)
    for name, deps in sorted(graph.items()):
        if name not in targets or targets[name][0] is None:
            continue
        src, test, lists = targets[name]
        for dep in sorted(deps):
            if dep in targets and targets[dep][0] is not None:
                dst = targets[dep][0]
                if not allowed(src, dst, test):
                    problems.append(f"{lists}: {name} ({src}) links {dep} ({dst})")
    for program, patterns in FORBIDDEN_CLOSURE.items():
        seen, todo = set(), [program]
        while todo:
            for dep in graph.get(todo.pop(), ()):
                if dep not in seen:
                    seen.add(dep)
                    todo.append(dep)
        for dep in sorted(seen):
            if any(re.search(p, dep) for p in patterns):
                problems.append(f"{program} links {dep} (directly or through another library)")


def main() -> int:
    repo = pathlib.Path(sys.argv[1]).resolve()
    problems: list = []
    check_includes(repo, problems)
    check_vector_code(repo, problems)
    if len(sys.argv) > 2:
        check_links(repo, pathlib.Path(sys.argv[2]), problems)
    for problem in problems:
        print(problem)
    if problems:
        print(f"layers: {len(problems)} breaks of ARCHITECTURE.md section 2", file=sys.stderr)
        return 1
    print("layers: every include" + (" and link" if len(sys.argv) > 2 else "") +
          " between Jetson folders follows the dependency rules")
    return 0


if __name__ == "__main__":
    sys.exit(main())
