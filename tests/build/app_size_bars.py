#!/usr/bin/env python3
"""Checks issue 25's bars on app/: no source file over 500 lines, no function over 150 lines, and no ImGui,
GLFW or GL include under app/model/ (the application model is tested without a display).

A function is a brace block at namespace or class scope whose head (the text since the previous ';', '{' or
'}') has a parameter list and is not a namespace, class, struct, enum, union or initializer; its length runs
from the line of its head's first token to the line of its closing brace. Comments, strings and character
literals are skipped; lambdas count toward the function they are written in.
Usage: app_size_bars.py SOURCE_DIR [--list N]   (--list N: also print the N longest functions)
"""
import pathlib
import re
import sys

MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 150
MODEL_FORBIDDEN = re.compile(r"#include\s*[<\"](imgui|backends/|GLFW|GL/|glad|EGL|render/)")
NOT_FUNCTION = re.compile(r"\b(namespace|class|struct|enum|union)\b|=\s*$|^\s*extern\s+\"C\"")


def strip_code(text):
    """Text with comments, strings and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else c)
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(text):
    """(name, first line, last line) of each function body in `text`."""
    code = strip_code(text)
    code = re.sub(r"^\s*#.*$", lambda m: " " * len(m.group(0)), code, flags=re.M)  # preprocessor lines
    found = []
    stack = []  # per open brace: None (transparent scope) or (name, first line) of a function
    head_start = 0
    i = 0
    while i < len(code):
        c = code[i]
        if c == "{":
            in_function = any(s is not None for s in stack)
            head = code[head_start:i]
            if in_function:
                stack.append("inner")
            elif "(" in head and not NOT_FUNCTION.search(head.strip()):
                first = head_start + (len(head) - len(head.lstrip()))
                name = re.findall(r"([~\w:]+)\s*\(", head)
                stack.append((name[0] if name else "?", code.count("\n", 0, first) + 1))
            else:
                stack.append(None)
            head_start = i + 1
        elif c == "}":
            top = stack.pop() if stack else None
            if isinstance(top, tuple):
                found.append((top[0], top[1], code.count("\n", 0, i) + 1))
            head_start = i + 1
        elif c == ";":
            head_start = i + 1
        i += 1
    return found


def main():
    src = pathlib.Path(sys.argv[1])
    show = int(sys.argv[sys.argv.index("--list") + 1]) if "--list" in sys.argv else 0
    problems, longest = [], []
    files = sorted(p for p in src.glob("app/**/*") if p.suffix in (".cpp", ".h"))
    for path in files:
        rel = path.relative_to(src)
        text = path.read_text(errors="replace")
        lines = text.count("\n") + (0 if text.endswith("\n") else 1)
        if lines > MAX_FILE_LINES:
            problems.append(f"{rel}: {lines} lines (at most {MAX_FILE_LINES})")
        if rel.parts[1] == "model" and MODEL_FORBIDDEN.search(text):
            problems.append(f"{rel}: includes ImGui, GLFW, GL or render/ (app/model/ has no display)")
        for name, first, last in functions(text):
            length = last - first + 1
            longest.append((length, f"{rel}:{first} {name}"))
            if length > MAX_FUNCTION_LINES:
                problems.append(f"{rel}:{first}: {name} is {length} lines (at most {MAX_FUNCTION_LINES})")
    for p in problems:
        print(p)
    longest.sort(reverse=True)
    for length, where in longest[:show]:
        print(f"  {length:4d} {where}")
    biggest = max((p.read_text(errors="replace").count("\n"), str(p.relative_to(src))) for p in files)
    print(f"app size bars: {len(files)} files, largest {biggest[1]} {biggest[0]} lines, "
          f"longest function {longest[0][1]} {longest[0][0]} lines: {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
