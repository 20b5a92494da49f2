#!/usr/bin/env python3
"""Lists the C++ functions and constructors over a line limit, as a table.

Usage: long_functions.py [--function-limit N] [--constructor-limit N]
                         [--allow FILE] [--all] ROOT...

Scans every .h/.hpp/.cpp/.cc file under each ROOT (a file or a directory).
A function's length is counted from the first line of its declaration to
its closing brace, both included. A constructor is a function named like
its class (`Foo::Foo(...)` or `Foo(...)` inside `struct Foo`).

The scan matches braces on the source with its comments, string and
character literals and preprocessor lines blanked out, so it needs no
compiler. Lambdas and local classes count as part of the function that
holds them.

The allow-list FILE holds one entry a line, `path function  # reason`,
where path is relative to the current directory as printed in the table;
`#` starts a comment and blank lines are ignored. An entry without a reason
is refused, and so is an entry that matches nothing (a function that was
split or renamed), so the list cannot go stale.

Prints a table of the functions over their limit (with --all, of every
function over half its limit) and exits 1 where one over its limit is not
allowed, 2 on bad arguments or a bad allow-list, 0 otherwise.
"""

import argparse
import os
import re
import sys

SOURCE_SUFFIXES = (".h", ".hpp", ".cpp", ".cc")


def blank_non_code(text):
    """Returns text with comments, literals and preprocessor lines turned
    into spaces; newlines are kept so positions map to the same lines."""
    out = []
    i = 0
    n = len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            # A preprocessor line, with its backslash continuations.
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append(" \n")
                    i += 2
                    continue
                out.append(" ")
                i += 1
            continue
        if c == "/" and text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" ")
                i += 1
            continue
        if c == "/" and text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
            continue
        raw = re.match(r'R"([^(\s]*)\(', text[i:i + 20]) if c == "R" else None
        if raw and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            close = ")" + raw.group(1) + '"'
            end = text.find(close, i + raw.end())
            end = n if end < 0 else end + len(close)
            out.append('"' + re.sub(r"[^\n]", " ", text[i + 1:end - 1]) + '"')
            i = end
            continue
        if c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):
            # A digit separator (1'000) is not a character literal.
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (min(j, n) - i - 1) + (c if j < n else ""))
            i = j + 1
            continue
        out.append(c)
        if c == "\n":
            line_start = True
        elif not c.isspace():
            line_start = False
        i += 1
    return "".join(out)


FUNCTION_TAIL = re.compile(
    r"\)\s*(?:const\b|noexcept\b(?:\s*\([^()]*\))?|override\b|final\b|mutable\b|"
    r"&&|&|->\s*[^{};=]+|\s)*$")
INIT_LIST = re.compile(r"\)\s*(?:noexcept\b(?:\s*\([^()]*\))?\s*)?:(?!:)")
NAME_BEFORE_PAREN = re.compile(r"((?:[A-Za-z_~][\w]*\s*::\s*)*(?:operator\s*[^\s(]+|~?[A-Za-z_]\w*))\s*$")


def function_name(header):
    """The (qualified) name before the parameter list of a declaration."""
    depth_angle = 0
    for i, c in enumerate(header):
        if c == "<":
            depth_angle += 1
        elif c == ">" and depth_angle > 0:
            depth_angle -= 1
        elif c == "(" and depth_angle == 0:
            m = NAME_BEFORE_PAREN.search(header[:i])
            if m:
                return re.sub(r"\s+", "", m.group(1))
    return "?"


def classify(header, in_init_list):
    """What a `{` opens at namespace or class scope, from the text since the
    last `;`, `{` or `}` of that scope: ns, class, init, function or data."""
    h = header.strip()
    if re.search(r"\bnamespace\b", h) or re.match(r'extern\s*"\s*"$', h):
        return "ns"
    if INIT_LIST.search(h) and re.search(r"[\w>]$", h):
        return "init"
    if FUNCTION_TAIL.search(h) or (INIT_LIST.search(h) and h.endswith("}")):
        if "=" in re.sub(r"operator\s*\S+|==|!=|<=|>=|->", "", h.split("(")[0]):
            return "data"  # a lambda or a value initialised at namespace scope
        return "function"
    if re.search(r"\b(class|struct|union|enum)\b", h) and "=" not in h:
        return "class"
    return "data"


def class_name(header):
    m = re.search(r"\b(?:class|struct|union)\s+(?:alignas\s*\([^)]*\)\s*)?([A-Za-z_]\w*)", header)
    return m.group(1) if m else ""


def scan(path):
    """Yields (name, kind, first line, last line) for each function in path."""
    with open(path, encoding="utf-8", errors="replace") as f:
        code = blank_non_code(f.read())
    line_of = []
    line = 1
    for c in code:
        line_of.append(line)
        if c == "\n":
            line += 1
    # Each frame: [kind, header text, header start, class name].
    stack = [["ns", "", 0, ""]]
    func_depth = 0  # brace depth inside the current function body
    func = None
    for i, c in enumerate(code):
        if func is not None:
            if c == "{":
                func_depth += 1
            elif c == "}":
                func_depth -= 1
                if func_depth == 0:
                    name, kind, start = func
                    yield name, kind, line_of[start], line_of[i]
                    func = None
                    stack[-1][1] = ""
            continue
        top = stack[-1]
        if c == "{":
            kind = classify(top[1], False)
            start = top[2] + (len(top[1]) - len(top[1].lstrip()))
            if kind == "function":
                name = function_name(top[1])
                parts = name.split("::")
                owner = parts[-2] if len(parts) >= 2 else top[3]
                is_ctor = parts[-1] == owner and owner != ""
                func = (name if len(parts) >= 2 or not top[3] else top[3] + "::" + name,
                        "constructor" if is_ctor else "function", start)
                func_depth = 1
            else:
                stack.append([kind, "", i + 1, class_name(top[1]) if kind == "class" else ""])
        elif c == "}":
            if len(stack) > 1:
                done = stack.pop()
                if done[0] == "init":
                    stack[-1][1] += "{}"
                else:
                    stack[-1][1] = ""
                    stack[-1][2] = i + 1
        elif c == ";" and top[0] != "init":
            top[1] = ""
            top[2] = i + 1
        else:
            if top[1] == "":
                top[2] = i
            top[1] += c


def source_files(roots):
    for root in roots:
        if os.path.isfile(root):
            yield root
            continue
        for dirpath, dirnames, filenames in os.walk(root):
            dirnames.sort()
            for name in sorted(filenames):
                if name.endswith(SOURCE_SUFFIXES):
                    yield os.path.join(dirpath, name)


def read_allow_list(path):
    """Returns {(path, function): reason}; exits 2 on a malformed entry."""
    allowed = {}
    with open(path, encoding="utf-8") as f:
        for number, raw in enumerate(f, 1):
            entry, _, reason = raw.partition("#")
            if not entry.strip():
                continue
            fields = entry.split()
            if len(fields) != 2 or not reason.strip():
                sys.exit(f"{path}:{number}: an entry is `path function  # reason`, got: {raw.strip()}")
            allowed[(os.path.normpath(fields[0]), fields[1])] = reason.strip()
    return allowed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("roots", nargs="+")
    parser.add_argument("--function-limit", type=int, default=80)
    parser.add_argument("--constructor-limit", type=int, default=60)
    parser.add_argument("--allow", help="allow-list file")
    parser.add_argument("--all", action="store_true", help="also list functions over half their limit")
    args = parser.parse_args()
    for root in args.roots:
        if not os.path.exists(root):
            parser.error(f"no such file or directory: {root}")
    if args.function_limit < 1 or args.constructor_limit < 1:
        parser.error("--function-limit and --constructor-limit must be at least 1")
    allowed = {}
    if args.allow:
        if not os.path.isfile(args.allow):
            parser.error(f"--allow: no such file: {args.allow}")
        try:
            allowed = read_allow_list(args.allow)
        except SystemExit as e:
            print(e, file=sys.stderr)
            return 2
    used = set()
    rows = []
    failures = 0
    for path in source_files(args.roots):
        for name, kind, first, last in scan(path):
            length = last - first + 1
            limit = args.constructor_limit if kind == "constructor" else args.function_limit
            show_from = limit // 2 + 1 if args.all else limit + 1
            if length < show_from:
                continue
            key = (os.path.normpath(path), name)
            status = ""
            if length > limit:
                if key in allowed:
                    status = "allowed"
                    used.add(key)
                else:
                    status = "OVER"
                    failures += 1
            rows.append((length, limit, kind, f"{path}:{first}", name, status))
    rows.sort(key=lambda r: (-r[0], r[3]))
    print(f"{'lines':>5} {'limit':>5}  {'kind':<11}  {'where':<50}  {'name':<40}  status")
    for length, limit, kind, where, name, status in rows:
        print(f"{length:>5} {limit:>5}  {kind:<11}  {where:<50}  {name:<40}  {status}")
    stale = sorted(set(allowed) - used)
    for path, name in stale:
        print(f"allow-list entry matches no function over its limit: {path} {name}")
    print(f"{failures} over the limit and not allowed, {len(used)} allowed, {len(stale)} stale allow-list entries")
    return 1 if failures or stale else 0


if __name__ == "__main__":
    sys.exit(main())
