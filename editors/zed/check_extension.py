"""Checks editors/zed without Zed: the extension's manifest and its languages.

- extension.toml parses (tomllib) and has what Zed requires (id, name, version,
  schema_version, authors, description), and the three grammars, each from this repository
  at a commit (`rev`) and a folder (`path`) that is that grammar;
- the grammars at `rev` are the ones in the tree (their generated parser, scanner and shared
  scanner code), so an extension built from the manifest gets today's grammars;
- each languages/<language>/config.toml names its grammar and file suffix, and the folder has
  highlights.scm and indents.scm (kept by sync-queries.py) and brackets.scm or outline.scm.

Usage: python3 editors/zed/check_extension.py
Prints one line per check and 'N passed, N failed'; exits 1 on any failure.
"""

import pathlib
import re
import subprocess
import sys
import tomllib

here = pathlib.Path(__file__).resolve().parent
repository = here.parents[1]
passed = failed = 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
        print(f"ok - {what}")
    else:
        failed += 1
        print(f"not ok - {what}")


def git(*args):
    result = subprocess.run(["git", "-C", str(repository), *args], capture_output=True, text=True)
    return result.stdout.strip() if result.returncode == 0 else None


try:
    manifest = tomllib.loads((here / "extension.toml").read_text(encoding="utf-8"))
    check(True, "extension.toml parses as TOML")
except (OSError, tomllib.TOMLDecodeError) as e:
    check(False, f"extension.toml parses as TOML: {e}")
    manifest = {}

for key in ("id", "name", "version", "description"):
    check(isinstance(manifest.get(key), str) and manifest[key], f"extension.toml has {key}")
check(manifest.get("schema_version") == 1, "schema_version 1")
check(isinstance(manifest.get("authors"), list) and manifest["authors"], "extension.toml has authors")

LANGUAGES = {
    # grammar: (folder in editors/tree-sitter, Zed language folder, file suffix)
    "skel": ("skel", "skel", "skel"),
    "skel_coords": ("coords", "skel-coords", "coords"),
    "skel_moves": ("moves", "skel-moves", "moves"),
}
grammars = manifest.get("grammars", {})
check(sorted(grammars) == sorted(LANGUAGES), f"grammars {sorted(LANGUAGES)} (got {sorted(grammars)})")
in_git = git("rev-parse", "--is-inside-work-tree") == "true"
for grammar, (folder, language, suffix) in LANGUAGES.items():
    entry = grammars.get(grammar, {})
    path = f"editors/tree-sitter/{folder}"
    check(entry.get("path") == path, f"{grammar}: path {path}")
    check(entry.get("repository") == "file:///path/to/skel", f"{grammar}: repository is the clone")
    grammar_js = repository / path / "grammar.js"
    text = grammar_js.read_text(encoding="utf-8") if grammar_js.is_file() else ""
    check(re.search(rf"name: '{grammar}'", text) is not None, f"{grammar}: {path} is that grammar")
    rev = entry.get("rev", "")
    check(re.fullmatch(r"[0-9a-f]{40}", rev) is not None, f"{grammar}: rev is a commit")
    if not in_git:
        print(f"SKIPPED: {grammar}: rev against the tree (not a git checkout)")
    else:
        sources = [f"{path}/src/parser.c", f"{path}/src/scanner.c", "editors/tree-sitter/common/scanner.h",
                   "editors/tree-sitter/common/unicode.h"]
        same = all(
            git("rev-parse", f"{rev}:{source}") is not None
            and git("rev-parse", f"{rev}:{source}") == git("hash-object", source)
            for source in sources
        )
        check(same, f"{grammar}: the grammar at rev {rev[:12]} is the one in the tree")
    config_path = here / "languages" / language / "config.toml"
    try:
        config = tomllib.loads(config_path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as e:
        check(False, f"{language}: config.toml parses: {e}")
        continue
    check(config.get("grammar") == grammar, f"{language}: config.toml grammar {grammar!r}")
    check(config.get("path_suffixes") == [suffix], f"{language}: path_suffixes [{suffix!r}]")
    check(config.get("block_comment") == ["/* ", " */"], f"{language}: /* */ comments")
    queries = {p.name for p in (here / "languages" / language).glob("*.scm")}
    check({"highlights.scm", "indents.scm"} <= queries, f"{language}: highlights.scm and indents.scm")
    check("outline.scm" in queries, f"{language}: outline.scm")

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
