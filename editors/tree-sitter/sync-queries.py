"""Writes each editor's tree-sitter queries from the grammars' own (one source for all).

editors/tree-sitter/<grammar>/queries/*.scm are the queries, with the capture names of
tree-sitter's highlighter (highlights, locals) and nvim-treesitter's (folds, indents). Editors
name some captures differently, and each reads queries from its own place:

  Neovim  editors/neovim/queries/<language>/      highlights, folds, indents, locals
  Helix   editors/helix/runtime/queries/<language>/  highlights, indents, locals
  Zed     editors/zed/languages/<language>/       highlights, indents (beside its
                                                   hand-written config.toml, brackets.scm,
                                                   outline.scm)

This script writes those copies, renaming captures per editor. A capture it has no name for,
for an editor that reads the file, is an error: a new capture needs a decision for every
editor.

Usage: python3 editors/tree-sitter/sync-queries.py [--check]
With --check it writes nothing, prints 'N passed, N failed' and exits 1 if a copy is missing
or out of date.
"""

import pathlib
import re
import sys

TREE_SITTER = pathlib.Path(__file__).resolve().parent
EDITORS = TREE_SITTER.parent

# grammar folder -> the language's name in Neovim (the parser's), Helix and Zed.
LANGUAGES = {
    "skel": {"neovim": "skel", "helix": "skel", "zed": "skel"},
    "coords": {"neovim": "skel_coords", "helix": "skel-coords", "zed": "skel-coords"},
    "moves": {"neovim": "skel_moves", "helix": "skel-moves", "zed": "skel-moves"},
}

SAME = object()  # the capture keeps its name
DROP = None  # the editor has no such capture: it is removed

# Per editor: where its queries go, which query files it reads, and each capture's name in it.
EDITOR_QUERIES = {
    "neovim": {
        "folder": lambda language: EDITORS / "neovim" / "queries" / language,
        "files": ["highlights", "folds", "indents", "locals"],
        # Neovim's core highlighter and nvim-treesitter (0.9 and later) use these names.
        "captures": {
            "comment": SAME, "keyword": SAME, "function": SAME, "constant.builtin": SAME,
            "number": SAME, "type": SAME, "variable": SAME, "variable.parameter": SAME,
            "punctuation.bracket": SAME, "punctuation.delimiter": SAME,
            "local.scope": SAME, "local.definition": SAME, "local.reference": SAME,
            "fold": SAME,
            "indent.begin": SAME, "indent.end": SAME, "indent.branch": SAME,
            "indent.ignore": SAME,
        },
    },
    "helix": {
        "folder": lambda language: EDITORS / "helix" / "runtime" / "queries" / language,
        "files": ["highlights", "indents", "locals"],
        # Helix's theme scopes; its indent queries know @indent and @outdent only.
        "captures": {
            "comment": SAME, "keyword": SAME, "function": SAME, "constant.builtin": SAME,
            "number": "constant.numeric", "type": SAME, "variable": SAME,
            "variable.parameter": SAME, "punctuation.bracket": SAME,
            "punctuation.delimiter": SAME,
            "local.scope": SAME, "local.definition": SAME, "local.reference": SAME,
            "indent.begin": "indent", "indent.branch": "outdent", "indent.end": DROP,
            "indent.ignore": DROP,
        },
    },
    "zed": {
        "folder": lambda language: EDITORS / "zed" / "languages" / language,
        "files": ["highlights", "indents"],
        # Zed's syntax theme keys; its indent queries pair @indent with the closing @end.
        "captures": {
            "comment": SAME, "keyword": SAME, "function": SAME, "constant.builtin": SAME,
            "number": SAME, "type": SAME, "variable": SAME, "variable.parameter": SAME,
            "punctuation.bracket": SAME, "punctuation.delimiter": SAME,
            "indent.begin": "indent", "indent.end": "end", "indent.branch": DROP,
            "indent.ignore": DROP,
        },
    },
}

CAPTURE = re.compile(r"(\s*)@([A-Za-z_][\w.]*)")
COMMENT_LINE = re.compile(r"^\s*;")


def translate(source, captures, where):
    """The query `source` with its captures renamed by `captures`; its leading comment
    replaced by a line that says where it comes from."""
    lines = source.splitlines(keepends=True)
    while lines and COMMENT_LINE.match(lines[0]):
        lines.pop(0)
    body = "".join(lines).lstrip("\n")

    def rename(match):
        name = match.group(2)
        if name not in captures:
            raise SystemExit(f"{where}: no name for capture @{name} (add it to sync-queries.py)")
        new = captures[name]
        if new is DROP:
            return ""
        return f"{match.group(1)}@{name if new is SAME else new}"

    # Patterns are separated by blank lines. A pattern left without a capture (every one
    # dropped) goes, with the comment above it.
    blocks = []
    for block in re.split(r"\n\s*\n", body.strip("\n")):
        lines = [translate_line(line, rename) for line in block.splitlines()]
        code = [line for line in lines if not COMMENT_LINE.match(line)]
        if code and not any("@" in line for line in code):
            continue
        blocks.append("\n".join(lines))
    return "\n\n".join(blocks) + "\n"


def translate_line(line, rename):
    """A line with its captures renamed: only outside comments and strings (predicates'
    arguments are strings)."""
    if COMMENT_LINE.match(line):
        return line
    parts = re.split(r'("(?:[^"\\]|\\.)*")', line)
    return "".join(p if i % 2 else CAPTURE.sub(rename, p) for i, p in enumerate(parts))


def copies():
    """Every editor's copy of every query: (path, text)."""
    for grammar, names in LANGUAGES.items():
        for editor, spec in EDITOR_QUERIES.items():
            for query in spec["files"]:
                source_path = TREE_SITTER / grammar / "queries" / f"{query}.scm"
                source = source_path.read_text(encoding="utf-8")
                relative = source_path.relative_to(EDITORS.parent)
                header = (
                    f"; Made from {relative.as_posix()} by editors/tree-sitter/sync-queries.py"
                    f" for {editor.capitalize()}: edit that file, then run the script.\n\n"
                )
                text = header + translate(source, spec["captures"], f"{relative} for {editor}")
                yield spec["folder"](names[editor]) / f"{query}.scm", text


def main():
    check = "--check" in sys.argv[1:]
    passed = failed = 0
    for path, text in copies():
        shown = path.relative_to(EDITORS.parent).as_posix()
        current = path.read_text(encoding="utf-8") if path.exists() else None
        if current == text:
            passed += 1
            continue
        if check:
            failed += 1
            print(f"not ok - {shown} is {'missing' if current is None else 'out of date'}")
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
            print(f"wrote {shown}")
            passed += 1
    if check:
        if failed:
            print("run: python3 editors/tree-sitter/sync-queries.py")
        print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
