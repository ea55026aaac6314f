"""Format the chapters' code cells for the book's column: ruff's formatter, 76 characters.

    python scripts/format_chapters.py [--check] [book/04_coiling_in.md ...]

A code cell of the built book shows 77 characters of a line at a 1280 px window (measured:
684 px of 14 px monospace less its padding); a longer line scrolls sideways on screen and
is cut on paper. Every code cell of every chapter (default: all of ``book/*.md``) is
formatted by ``ruff format --line-length 76``, after a comment that would end a too-long
line is moved onto its own line above (ruff would otherwise break the code around it).
Lines ruff cannot shorten (a long string) are listed: shorten them by hand. ``--check``
changes nothing and fails if a chapter is not formatted or has a line too long
(``tests/test_layout.py`` runs it).
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from pathlib import Path

root = Path(__file__).resolve().parents[1]
LINE_LENGTH = 76
"""What the formatter aims at; the column holds 77 characters."""
COLUMN_CHARS = 77
FENCE = re.compile(r"^```\{code-cell\}[^\n]*\n(?P<body>.*?)^```[ \t]*$", re.S | re.M)
MAGIC = re.compile(r"^(\s*)([%!].*)$", re.M)
TRAILING = re.compile(r"^(?P<indent>\s*)(?P<code>\S.*?)(?P<gap>\s{2,})(?P<comment>#(?!\s*noqa).*)$")


def _split(body: str) -> tuple[str, str]:
    """A code cell's body as (its option block, its code): the ``---`` YAML or ``:key:``
    lines at its top are options, not Python."""
    lines = body.splitlines(keepends=True)
    if lines and lines[0].strip() == "---":
        end = next(i for i in range(1, len(lines)) if lines[i].strip() == "---")
        return "".join(lines[: end + 1]), "".join(lines[end + 1 :])
    k = 0
    while k < len(lines) and lines[k].startswith(":") and ":" in lines[k][1:]:
        k += 1
    return "".join(lines[:k]), "".join(lines[k:])


def lift_comments(code: str) -> str:
    """Each trailing comment of a line longer than the column, on its own line above."""
    out = []
    for line in code.splitlines():
        m = TRAILING.match(line)
        if len(line) > LINE_LENGTH and m and not _in_string(m.group("code")):
            out.append(f"{m.group('indent')}{m.group('comment')}")
            out.append(f"{m.group('indent')}{m.group('code').rstrip()}")
        else:
            out.append(line)
    return "\n".join(out) + ("\n" if code.endswith("\n") else "")


STRING_LINE = re.compile(  # not a triple-quoted string (a docstring): its pieces would break
    r"^(?P<indent>\s+)(?P<prefix>[rRfFuU]{0,2})(?P<q>[\"'])(?!(?P=q){2})(?P<text>.*)(?P=q)"
    r"(?P<tail>,?)$"
)


def split_strings(code: str) -> str:
    """Each line that is one long string literal inside brackets (where ruff puts a long
    argument) split at spaces into adjacent literals, each fitting the column."""
    out = []
    for line in code.splitlines():
        m = STRING_LINE.match(line)
        if len(line) <= LINE_LENGTH or m is None or "\\" in m.group("text"):
            out.append(line)
            continue
        indent, prefix, q = m.group("indent"), m.group("prefix"), m.group("q")
        room = LINE_LENGTH - len(indent) - len(prefix) - 2
        pieces = _pieces(m.group("text"), room, braces="f" in prefix.lower())
        out += [f"{indent}{prefix}{q}{piece}{q}" for piece in pieces]
        out[-1] += m.group("tail")
    return "\n".join(out) + ("\n" if code.endswith("\n") else "")


def _pieces(text: str, room: int, *, braces: bool) -> list[str]:
    """``text`` cut after spaces outside ``{...}`` into pieces of at most ``room``
    characters, as even as the spaces allow (a piece with no space to cut at stays long)."""
    cuts = [0]
    depth = 0
    spaces = []
    for i, c in enumerate(text):
        if braces and c in "{}":
            depth += 1 if c == "{" else -1
        elif c == " " and depth == 0:
            spaces.append(i + 1)
    n = -(-len(text) // room)  # pieces needed
    while len(text) - cuts[-1] > room:
        target = cuts[-1] + (len(text) - cuts[-1]) / (n - len(cuts) + 1)
        fits = [k for k in spaces if cuts[-1] < k <= cuts[-1] + room]
        if not fits:
            break
        cuts.append(min(fits, key=lambda k: abs(k - target)))
    return [text[a:b] for a, b in zip(cuts, [*cuts[1:], len(text)], strict=True)]


def wrap_comments(code: str) -> str:
    """Each comment line longer than the column wrapped at words, same indent."""
    import textwrap

    out = []
    for line in code.splitlines():
        stripped = line.lstrip()
        if len(line) > LINE_LENGTH and stripped.startswith("# ") and "noqa" not in line:
            indent = line[: len(line) - len(stripped)]
            out += textwrap.wrap(
                stripped[2:],
                LINE_LENGTH,
                initial_indent=f"{indent}# ",
                subsequent_indent=f"{indent}# ",
                break_long_words=False,
                break_on_hyphens=False,
            )
        else:
            out.append(line)
    return "\n".join(out) + ("\n" if code.endswith("\n") else "")


def _in_string(code: str) -> bool:
    """Whether ``code`` ends inside a string literal (then its '#' is not a comment)."""
    return code.count('"') % 2 == 1 or code.count("'") % 2 == 1


def _ruff(codes: list[str]) -> list[str]:
    """``ruff format`` of each piece of code (magics kept), in one run."""
    with tempfile.TemporaryDirectory() as folder:
        paths = []
        for n, code in enumerate(codes):
            path = Path(folder) / f"cell_{n:04d}.py"
            path.write_text(MAGIC.sub(r"\1#__magic__\2", code))
            paths.append(path)
        ruff = Path(sys.executable).with_name("ruff")  # the lock's ruff: the tests' format
        if not ruff.exists():
            raise SystemExit(
                f"format_chapters.py: no ruff beside {sys.executable}: run it with "
                ".venv/bin/python (which 'bash scripts/run test' sets up)"
            )
        subprocess.run(
            [ruff, "format", "--quiet", "--line-length", str(LINE_LENGTH), "--no-cache", folder],
            check=True,
        )
        return [re.sub(r"# ?__magic__", "", p.read_text()) for p in paths]


def formatted(text: str) -> str:
    """The chapter ``text`` with every code cell formatted."""
    cells = list(FENCE.finditer(text))
    parts = [_split(m.group("body")) for m in cells]
    codes = _ruff([lift_comments(code) for _, code in parts])
    codes = _ruff([wrap_comments(split_strings(code)) for code in codes])
    out, last = [], 0
    for m, (options, _), code in zip(cells, parts, codes, strict=True):
        start, end = m.span("body")
        out += [text[last:start], options, code]
        last = end
    out.append(text[last:])
    return "".join(out)


def long_lines(text: str) -> list[str]:
    """The code lines of ``text`` wider than the column."""
    return [
        line
        for m in FENCE.finditer(text)
        for line in _split(m.group("body"))[1].splitlines()
        if len(line) > COLUMN_CHARS
    ]


def chapters(args: list[str]) -> list[Path]:
    if args:
        return [Path(a) for a in args]
    return [p for p in sorted((root / "book").glob("*.md")) if "```{code-cell}" in p.read_text()]


def main(argv: list[str]) -> int:
    check = "--check" in argv
    status = 0
    for path in chapters([a for a in argv if a != "--check"]):
        text = path.read_text()
        new = formatted(text)
        if check and new != text:
            print(f"{path}: not formatted (python scripts/format_chapters.py {path})")
            status = 1
        elif not check and new != text:
            path.write_text(new)
            print(f"{path}: formatted")
        for line in long_lines(new):
            print(f"{path}: {len(line)} > {COLUMN_CHARS} characters: {line.strip()[:70]}")
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
