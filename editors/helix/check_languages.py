"""Checks editors/helix/languages.toml without Helix: it parses (tomllib), and its entries
are the ones skel needs: a language per file kind with the right file types and comment
tokens, each naming a language server that is defined and starts skel-lsp, and a tree-sitter
grammar whose source is the repository's (editors/tree-sitter/FOLDER, a grammar of that name
with its generated parser) and whose queries are in runtime/queries/LANGUAGE.

Usage: python3 editors/helix/check_languages.py [languages.toml]
Prints one line per check and 'N passed, N failed'; exits 1 on any failure.
"""

import pathlib
import re
import sys
import tomllib

path = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).with_name("languages.toml"))
passed = failed = 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
        print(f"ok - {what}")
    else:
        failed += 1
        print(f"not ok - {what}")


try:
    config = tomllib.loads(path.read_text(encoding="utf-8"))
    check(True, f"{path.name} parses as TOML")
except (OSError, tomllib.TOMLDecodeError) as e:
    check(False, f"{path.name} parses as TOML: {e}")
    config = {}

servers = config.get("language-server", {})
check(servers.get("skel-lsp", {}).get("command") == "skel-lsp", "language-server.skel-lsp runs skel-lsp")

languages = {entry.get("name"): entry for entry in config.get("language", [])}
check(
    sorted(languages) == ["skel", "skel-coords", "skel-moves"],
    f"languages skel, skel-coords and skel-moves (got {sorted(languages)})",
)
grammars = {entry.get("name"): entry for entry in config.get("grammar", [])}
repository = pathlib.Path(__file__).resolve().parents[2]
PLACEHOLDER = "/path/to/skel/"
for name, file_type, grammar, folder in [
    ("skel", "skel", "skel", "skel"),
    ("skel-coords", "coords", "skel_coords", "coords"),
    ("skel-moves", "moves", "skel_moves", "moves"),
]:
    entry = languages.get(name, {})
    check(entry.get("file-types") == [file_type], f"{name}: file-types [{file_type!r}]")
    check(entry.get("scope") == f"source.{name}", f"{name}: scope source.{name}")
    check(
        entry.get("block-comment-tokens") == {"start": "/*", "end": "*/"} and "comment-token" not in entry,
        f"{name}: /* */ block comments and no line comment",
    )
    used = entry.get("language-servers", [])
    check(used == ["skel-lsp"], f"{name}: language-servers ['skel-lsp']")
    for server in used:
        name_of = server if isinstance(server, str) else server.get("name")
        check(name_of in servers, f"{name}: language server {name_of!r} is defined")
    check(entry.get("grammar") == grammar, f"{name}: grammar {grammar!r}")
    source = grammars.get(grammar, {}).get("source", {}).get("path", "")
    check(
        source == f"{PLACEHOLDER}editors/tree-sitter/{folder}",
        f"{name}: grammar {grammar!r} is defined, from editors/tree-sitter/{folder} of the clone",
    )
    grammar_dir = repository / "editors" / "tree-sitter" / folder
    grammar_js = (grammar_dir / "grammar.js").read_text(encoding="utf-8") if grammar_dir.is_dir() else ""
    check(
        re.search(rf"name: '{grammar}'", grammar_js) is not None and (grammar_dir / "src" / "parser.c").is_file(),
        f"{name}: editors/tree-sitter/{folder} is the grammar {grammar!r}, with its generated parser",
    )
    queries = path.parent / "runtime" / "queries" / name
    check(
        all((queries / f"{q}.scm").is_file() for q in ("highlights", "indents", "locals")),
        f"{name}: runtime/queries/{name} has highlights, indents and locals",
    )
    indent = entry.get("indent", {})
    check(
        isinstance(indent.get("tab-width"), int) and isinstance(indent.get("unit"), str),
        f"{name}: indent has tab-width and unit",
    )

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
