#!/usr/bin/python3
"""Lists the longest functions of the C++ sources under the given folders.

    tools/function_lengths.py [--max N] [--top K] FOLDER...

A function's length is the number of lines from the line of its opening brace to the line of
its closing one; lambdas and local classes count in the function that holds them. With --max N
the exit status is 1 when a function is longer than N lines (each one is listed). The parser is
a heuristic over comment- and string-free text: a brace opens a function body when the text
before it, back to the previous ';', '{' or '}', ends in a parameter list (optionally followed
by const, noexcept, override, a trailing return type or a constructor's initialiser list).
"""
import argparse
import pathlib
import re
import sys

SIGNATURE_END = re.compile(
    r"\)\s*(const\s*)?(noexcept(\([^()]*\))?\s*)?(override\s*|final\s*)*(->\s*[\w:<>,\s&*]+)?\s*$")
CONTROL = re.compile(r"^\s*(if|for|while|switch|catch|else\s+if)\b")


def strip(text):
    """Comments, string and character literals replaced by spaces (line breaks kept)."""
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|R"(\w*)\(.*?\)\1"|"(\\.|[^"\\\n])*"|\'(\\.|[^\'\\\n])*\'',
                         re.S)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def header_of(text, brace):
    """The text before `brace` back to the previous ';', '{' or '}' (the statement's head)."""
    start = max(text.rfind(c, 0, brace) for c in ";{}") + 1
    return re.sub(r"\b(public|private|protected)\s*:(?!:)", " ", text[start:brace])


def strip_initialiser_list(head):
    """A constructor's head without its ': member_(…), …' initialiser list."""
    depth = 0
    for k, c in enumerate(head):
        if c in "(<":
            depth += 1
        elif c in ")>":
            depth -= 1
        elif c == ":" and depth == 0 and head[k + 1:k + 2] != ":" and head[k - 1:k] != ":":
            return head[:k]
    return head


def functions(path):
    text = strip(path.read_text(encoding="utf-8", errors="replace"))
    line_of = [0] * (len(text) + 1)
    line = 1
    for k, c in enumerate(text):
        line_of[k] = line
        if c == "\n":
            line += 1
    stack = []  # (is_function_start, name, start_line)
    inside = 0  # number of open function bodies
    found = []
    for k, c in enumerate(text):
        if c == "{":
            head = header_of(text, k)
            is_function = False
            if inside == 0:
                candidate = strip_initialiser_list(head).rstrip()
                if SIGNATURE_END.search(candidate) and not CONTROL.match(candidate) \
                        and "=" not in candidate.split("(")[0]:
                    is_function = True
            name = re.sub(r"\s+", " ", head.strip().split("(")[0])[-60:] if is_function else ""
            stack.append((is_function, name, line_of[k]))
            if is_function:
                inside += 1
        elif c == "}" and stack:
            is_function, name, start = stack.pop()
            if is_function:
                inside -= 1
                found.append((line_of[k] - start + 1, f"{path}:{start}", name))
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("folders", nargs="+")
    parser.add_argument("--max", type=int, help="fail when a function is longer")
    parser.add_argument("--top", type=int, default=10, help="how many to list (default 10)")
    arguments = parser.parse_args()
    found = []
    for folder in arguments.folders:
        for path in sorted(pathlib.Path(folder).rglob("*")):
            if path.suffix in (".cpp", ".hpp"):
                found.extend(functions(path))
    found.sort(reverse=True)
    too_long = [f for f in found if arguments.max is not None and f[0] > arguments.max]
    for length, where, name in (too_long if arguments.max is not None else found[:arguments.top]):
        print(f"{length:5d}  {where}  {name}")
    if arguments.max is not None:
        print(f"{len(too_long)} of {len(found)} functions longer than {arguments.max} lines; "
              f"longest {found[0][0] if found else 0}")
        return 1 if too_long else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
