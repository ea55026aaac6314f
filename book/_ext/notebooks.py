"""Every chapter with code, downloadable from its page as an executed notebook.

The chapters are MyST Markdown, executed by myst-nb into ``_build/jupyter_execute``. That
notebook still speaks MyST: ``{glue:text}`` placeholders where the text quotes a number,
``{numref}`` and ``{eq}`` where it cites a figure or an equation, fenced directives for
the maths, the exercises and the boxes. Plain Jupyter and Colab show all of that as raw
syntax. This Sphinx extension writes, for every page whose executed notebook has a code
cell, a cleaned copy that they show as the book does, and offers it in the page's
download menu (sphinx-book-theme's header dropdown) as ".ipynb":

- the glued values written into the text, formatted as myst-nb formats them (they come
  from ``<docname>.glue.json``, which myst-nb writes beside the executed notebook: the
  glues made with ``display=False`` are no longer in its outputs);
- cross-references as the HTML shows them ("Fig. 4.2", "(3.4)", "Exercise 6.3", the
  chapter's number and title), read from the build environment;
- ``{math}`` and ``{glue:math}`` as ``$$ ... $$`` with the book's equation number as a
  ``\\tag``; exercises, solutions and admonitions as block quotes or bold headings, their
  content kept; headings numbered as in the HTML; figure captions as a markdown cell under
  the figure's code cell;
- every code cell as executed, outputs included. A widget's output also carries a PNG of
  the state it shows (read from the saved widget state), for a Jupyter that cannot restore
  the widget; cells the book hides are collapsed (``jupyter.source_hidden``);
- a first markdown cell that says how to run the notebook (``pip install`` of the library,
  with the ``viz`` extra when the code draws), and, if the chapter imports ``myst_nb``, a
  first code cell that stands in for ``myst_nb.glue`` when myst-nb is not installed;
- no jupytext metadata.

The notebooks go to ``_notebooks/<docname>.ipynb`` in the HTML output (so into the book's
zip too). The conversion is :func:`clean_notebook`, a plain function of the executed
notebook, its glue data and the resolved references (:class:`References`, from a build
environment): ``python book/_ext/notebooks.py [BUILD_DIR] [OUT_DIR]`` runs it on an
existing build, without building. A construct it cannot convert is a warning (the book
builds with ``-W``).
"""

from __future__ import annotations

import base64
import copy
import json
import pickle
import posixpath
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import nbformat
from docutils.nodes import make_id

ROOT = Path(__file__).resolve().parents[2]
FOLDER = "_notebooks"  # under the HTML output: _notebooks/<docname>.ipynb
ADDED = "dragon_book"  # cell metadata key marking the cells this extension adds
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
GLUE_STANDIN = """\
# Added to the download: the book keeps the numbers its text quotes with myst_nb.glue (the
# text already shows them). Without myst-nb, a stand-in that only displays the values.
try:
    import myst_nb  # noqa: F401
except ImportError:
    import sys
    import types

    import IPython.display

    def _glue(name, variable, display=True):
        if display:
            IPython.display.display(variable)

    sys.modules["myst_nb"] = types.ModuleType("myst_nb")
    sys.modules["myst_nb"].glue = _glue
"""
DRAWING = re.compile(
    r"\bdragon_lib\.viz\b|^\s*from\s+dragon_lib\s+import\s+[^\n]*\bviz\b"
    r"|^\s*(?:import|from)\s+(?:matplotlib|ipywidgets)\b|^%matplotlib",
    re.MULTILINE,
)
ADMONITIONS = {  # docutils' admonitions and their titles
    "attention": "Attention",
    "caution": "Caution",
    "danger": "Danger",
    "error": "Error",
    "hint": "Hint",
    "important": "Important",
    "note": "Note",
    "seealso": "See also",
    "tip": "Tip",
    "warning": "Warning",
}
BOXES = {"admonition", "dropdown", "margin", "sidebar", "topic", "epigraph", "card"}
DROPPED = {"tableofcontents", "toctree", "exercise-end", "solution-end", "index"}


# --- cross-references, as the HTML shows them ---------------------------------------


@dataclass
class References:
    """What the built pages show for a cross-reference, from the build environment.

    Only plain data is kept (numbers, titles, labels), so that it can be made from a
    running Sphinx build (:meth:`from_env`) or from the environment an earlier build
    pickled (:func:`load_references`).
    """

    fignumbers: dict[str, dict[str, dict[str, tuple[int, ...]]]]
    secnumbers: dict[str, dict[str, tuple[int, ...]]]
    titles: dict[str, str]
    labels: dict[str, tuple[str, str, str]]
    anonlabels: dict[str, tuple[str, str]]
    equations: dict[str, tuple[str, int]]
    exercises: dict[str, tuple[str, str]]  # label -> (docname, title)
    numfig_format: dict[str, str]
    eqref_format: str = "({number})"
    numsep: str = "."
    srcdir: str = str(ROOT)  # where a page's images are, beside its source
    project: str = "The Bench Dragon"

    @classmethod
    def from_env(cls, env) -> References:
        exercises = {}
        for label, entry in getattr(env, "sphinx_exercise_registry", {}).items():
            if entry.get("type") == "exercise":
                subtitle = [
                    n.astext()
                    for n in entry["node"].findall()
                    if type(n).__name__ == "exercise_subtitle"
                ]
                exercises[label] = (entry["docname"], subtitle[0] if subtitle else "")
        std = env.domaindata.get("std", {})
        return cls(
            fignumbers=dict(env.toc_fignumbers),
            secnumbers=dict(env.toc_secnumbers),
            titles={doc: title.astext() for doc, title in env.titles.items()},
            labels={k: tuple(v) for k, v in std.get("labels", {}).items()},
            anonlabels={k: tuple(v) for k, v in std.get("anonlabels", {}).items()},
            equations=dict(env.domaindata.get("math", {}).get("objects", {})),
            exercises=exercises,
            numfig_format=dict(env.config.numfig_format),
            eqref_format=env.config.math_eqref_format or "({number})",
            numsep=getattr(env.config, "math_numsep", "."),
            srcdir=str(env.srcdir),
            project=getattr(env.config, "html_title", "") or env.config.project,
        )

    @staticmethod
    def _number(numbers: tuple[int, ...]) -> str:
        return ".".join(map(str, numbers))

    def section_number(self, docname: str, anchor: str = "") -> str:
        """ "4" for a chapter, "4.2" for its second section ("" if not numbered)."""
        numbers = self.secnumbers.get(docname, {}).get(("#" + anchor) if anchor else "")
        return self._number(numbers) if numbers else ""

    def doc(self, docname: str) -> str | None:
        """The page's title, after its number as the table of contents shows it."""
        if docname not in self.titles:
            return None
        number = self.section_number(docname)
        return f"{number}. {self.titles[docname]}" if number else self.titles[docname]

    def equation(self, label: str) -> str | None:
        """The equation's number, "4.1", or None."""
        docname, _ = self.equations.get(label, (None, None))
        if docname is None:
            return None
        numbers = self.fignumbers.get(docname, {}).get("displaymath", {})
        number = self._number(numbers.get(make_id("equation-" + label), ()))
        return self.numsep.join(number.rsplit(".", 1)) if number else None

    def eq(self, label: str) -> str | None:
        number = self.equation(label)
        return None if number is None else self.eqref_format.format(number=number)

    def _target(self, label: str) -> tuple[str, str, str | None] | None:
        if label in self.labels:
            return self.labels[label]
        if label in self.anonlabels:
            return (*self.anonlabels[label], None)
        return None

    def numbered(self, label: str) -> tuple[str, str] | None:
        """(figure type, number) of a numbered target: ("figure", "4.2")."""
        target = self._target(label)
        if target is None:
            return None
        docname, labelid, _ = target
        for figtype, numbers in self.fignumbers.get(docname, {}).items():
            if labelid in numbers:
                return figtype, self._number(numbers[labelid])
        number = self.section_number(docname, labelid) or self.section_number(docname)
        return ("section", number) if number else None

    def numref(self, label: str, title: str | None = None) -> str | None:
        found = self.numbered(label)
        if found is None:
            return None
        figtype, number = found
        form = title if title is not None else self.numfig_format.get(figtype, "%s")
        target = self._target(label)
        if "{name}" in form or "{number}" in form:
            return form.format(name=target[2] or "", number=number)
        return form % number if "%s" in form else form

    def ref(self, label: str, title: str | None = None) -> str | None:
        if title is not None:
            return title if self._target(label) or label in self.exercises else None
        if label in self.exercises:  # sphinx-exercise shows a :ref: to one as :numref:
            return self.numref(label)
        target = self._target(label)
        return target[2] if target and target[2] else None

    def exercise(self, label: str) -> str:
        """ "Exercise 6.3", or "Exercise" for an unnumbered one."""
        found = self.numbered(label) if label else None
        if found and found[0] == "exercise":
            return self.numfig_format.get("exercise", "Exercise %s") % found[1]
        return "Exercise"


def load_references(doctrees: Path) -> References:
    """The references of the build whose ``.doctrees`` folder is given (its pickled env)."""
    with open(Path(doctrees) / "environment.pickle", "rb") as file:
        return References.from_env(pickle.load(file))


# --- markdown -------------------------------------------------------------------------

FENCE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>`{3,}|~{3,}|:{3,})(?P<info>.*)$")
INLINE = re.compile(
    r"(?P<role>\{(?P<name>[A-Za-z][\w:+.-]*)\})?(?<!`)(?P<ticks>`+)(?!`)(?P<body>.+?)"
    r"(?<!`)(?P=ticks)(?!`)",
    re.DOTALL,
)
EXPLICIT = re.compile(r"^(?P<title>.*?)\s*<(?P<target>[^<>]+)>$", re.DOTALL)
TARGET_LINE = re.compile(r"^\s*\((?P<label>[^()\s]+)\)=\s*$")
COMMENT_LINE = re.compile(r"^\s*%")
OPTION = re.compile(r"^:(?P<key>[\w-]+):(?:\s+(?P<value>.*))?$")
HEADING = re.compile(r"^(?P<marks>#{1,6})\s+(?P<text>.*?)\s*#*\s*$")
# a label follows its closing $$ on the same line (MyST's dollarmath); "(2)" starting the
# next paragraph is text
LABELLED_DOLLARS = re.compile(r"\$\$(?P<math>.+?)\$\$[ \t]*\((?P<label>[^()\s]+)\)", re.DOTALL)
LOCAL_LINK = re.compile(
    r"(?<!!)\[(?P<text>[^\]]+)\]\((?P<href>[^()\s:]+\.(?:md|ipynb|rst)(?:#[^()\s]*)?)\)"
)
LIST_START = re.compile(r"^\s*(?:\d+[.)]|[-+*])(?:\s|$)")


@dataclass
class _Context:
    """What the conversion of one notebook needs, and what it reports."""

    docname: str
    refs: References
    glue: Callable[[str, str], dict | None]  # (docname, key) -> the glued output
    exercise_titles: dict[str, str]
    problems: list[str] = field(default_factory=list)
    attachments: dict[str, dict[str, str]] = field(default_factory=dict)
    first_heading: bool = True

    def problem(self, text: str) -> None:
        self.problems.append(text)

    def attach(self, mime: str, data: str) -> str:
        name = f"glue{len(self.attachments) + 1}.{mime.split('/')[-1].split('+')[0]}"
        self.attachments[name] = {mime: data}
        return name


def _glue_text(output: dict, fmt: str) -> str:
    from myst_nb.core.variables import format_plain_text  # the book's own formatting

    return format_plain_text(output["data"]["text/plain"], fmt)


def _strip_latex(source: str) -> str:
    from myst_nb.core.render import strip_latex_delimiters

    return strip_latex_delimiters(source)


def _glue_lookup(ctx: _Context, key: str) -> tuple[dict | None, str]:
    docname = ctx.docname
    if "::" in key:  # path::key, glued in another document
        path, key = key.split("::", 1)
        path = re.sub(r"\.(md|ipynb)$", "", path)
        docname = posixpath.normpath(posixpath.join(posixpath.dirname(ctx.docname), path))
    output = ctx.glue(docname, key)
    if output is None:
        ctx.problem(f"no glued value {key!r} in {docname}")
    return output, key


def _role(ctx: _Context, name: str, body: str) -> str:
    """The text a role shows in the HTML book."""
    explicit = EXPLICIT.match(body)
    title, target = (explicit["title"], explicit["target"]) if explicit else (None, body)
    if name == "glue:text":
        key, fmt = body.rsplit(":", 1) if ":" in body.replace("::", "") else (body, "s")
        output, key = _glue_lookup(ctx, key)
        if output is None:
            return body
        if "text/plain" not in output["data"]:
            ctx.problem(f"glued {key!r} has no text/plain")
            return body
        return _glue_text(output, fmt)
    if name in ("glue:md", "glue", "glue:", "glue:any"):
        key = body.rsplit(":", 1)[0] if name == "glue:md" and ":" in body else body
        output, key = _glue_lookup(ctx, key)
        if output is None:
            return body
        lines = _glue_any(ctx, output, inline=True, prefer_markdown=name == "glue:md")
        return " ".join(lines)
    if name == "eq":
        found = ctx.refs.eq(target)
    elif name == "numref":
        found = ctx.refs.numref(target, title)
    elif name == "ref":
        found = ctx.refs.ref(target, title)
    elif name == "doc":
        path = re.sub(r"\.(md|ipynb|rst)$", "", target)
        base = "" if path.startswith("/") else posixpath.dirname(ctx.docname)
        docname = posixpath.normpath(posixpath.join(base, path.lstrip("/")))
        shown = ctx.refs.doc(docname)
        found = title if title is not None and shown else (shown and f"*{shown}*")
    elif name == "math":
        return f"${body}$"
    elif name in ("sub", "sup", "kbd"):
        return f"<{name}>{body}</{name}>"
    elif name in ("code", "literal", "samp", "file", "command"):
        return f"`{body}`"
    elif name == "abbr":
        return re.sub(r"\s*\(.*\)$", "", body)
    elif name in ("term", "download", "guilabel", "menuselection", "dfn"):
        return title or target
    else:
        ctx.problem(f"unknown role {{{name}}}`{body}`")
        return title or target
    if found is None:
        ctx.problem(f"cannot resolve {{{name}}}`{body}`")
        return title or target
    return found


def _inline(ctx: _Context, text: str) -> str:
    """Roles replaced by their text, links to other pages by their words."""

    def replace(match: re.Match) -> str:
        if not match["role"]:
            return match[0]  # plain inline code stays
        return _role(ctx, match["name"], match["body"])

    def labelled_math(match: re.Match) -> str:
        number = ctx.refs.equation(match["label"])
        tag = f" \\tag{{{number}}}" if number else ""
        if number is None:
            ctx.problem(f"no number for the equation {match['label']!r}")
        return f"$${match['math'].strip()}{tag}$$"

    converted = INLINE.sub(replace, text)
    converted = LABELLED_DOLLARS.sub(labelled_math, converted)
    converted = LOCAL_LINK.sub(lambda m: m["text"], converted)
    before, after = text.split("\n"), converted.split("\n")
    if len(before) == len(after):  # a value at a line's start must not start a list
        after = [
            re.sub(r"^(\s*\d+)([.)])", r"\1\\\2", new)
            if LIST_START.match(new) and not LIST_START.match(old)
            else new
            for old, new in zip(before, after, strict=True)
        ]
    return "\n".join(after)


def _display_math(latex: str, number: str | None, nowrap: bool = False) -> list[str]:
    """One line of ``$$ ... $$``, wrapped as Sphinx wraps it for MathJax.

    One line, because Jupyter finds the maths before it reads the markdown: a display
    block over several lines inside a block quote would carry the quote's ``>`` marks.
    """
    if nowrap:
        body = latex.strip()
    else:
        parts = [part.strip() for part in latex.split("\n\n") if part.strip()]
        wrapped = [rf"\begin{{split}}{p}\end{{split}}" if r"\\" in p else p for p in parts]
        body = r" \\ ".join(wrapped)
        if len(parts) > 1:
            body = rf"\begin{{aligned}}{body}\end{{aligned}}"
    lines = (re.sub(r"(?<!\\)%.*$", "", line).strip() for line in body.splitlines())
    body = " ".join(line for line in lines if line)  # a TeX comment would end the line
    tag = rf" \tag{{{number}}}" if number else ""
    return [f"$${body}{tag}$$"]


def _glue_any(
    ctx: _Context, output: dict, *, inline: bool, prefer_markdown: bool = False
) -> list[str]:
    """A glued output as markdown: its markdown, maths, image, HTML or plain text."""
    data = output["data"]
    order = ["text/markdown", "text/latex", "image/png", "image/jpeg", "text/html", "text/plain"]
    if prefer_markdown and "text/markdown" not in data:
        ctx.problem("a {glue:md} value has no text/markdown")
    for mime in order:
        if mime not in data:
            continue
        value = data[mime]
        value = "".join(value) if isinstance(value, list) else value
        if mime == "text/markdown":
            return value.strip("\n").split("\n")
        if mime == "text/latex":
            latex = _strip_latex(value)
            return [f"${latex}$"] if inline else _display_math(latex, None)
        if mime.startswith("image/"):
            return [f"![]({'attachment:' + ctx.attach(mime, value.strip())})"]
        if mime == "text/html":
            return value.strip("\n").split("\n")
        return [value] if inline else ["```", *value.split("\n"), "```"]
    ctx.problem(f"a glued value with no mime type shown: {sorted(data)}")
    return []


def _parse_directive(body: list[str]) -> tuple[dict[str, Any], list[str]]:
    """A directive's options (``:key: value`` lines or a ``---`` YAML block) and content."""
    options: dict[str, Any] = {}
    i = 0
    if body and body[0].strip() == "---":
        end = next((j for j in range(1, len(body)) if body[j].strip() == "---"), None)
        if end is not None:
            import yaml

            options = yaml.safe_load("\n".join(body[1:end])) or {}
            i = end + 1
    else:
        while i < len(body) and (option := OPTION.match(body[i].strip())):
            options[option["key"]] = (option["value"] or "").strip()
            i += 1
    content = body[i:]
    while content and not content[0].strip():
        content = content[1:]
    while content and not content[-1].strip():
        content = content[:-1]
    return options, content


def _quote(title: str, lines: list[str]) -> list[str]:
    """A block quote with a bold title."""
    out = [f"**{title}**", ""] if title else []
    out += lines
    return [("> " + line).rstrip() for line in out]


def _directive(ctx: _Context, name: str, argument: str, body: list[str]) -> list[str]:
    """The markdown that stands for one MyST directive."""
    options, content = _parse_directive(body)
    label = options.get("label") or options.get("name") or ""
    if name in ("math", "glue:math"):
        if name == "glue:math":
            output, key = _glue_lookup(ctx, argument.strip())
            if output is None:
                return []
            if "text/latex" not in output["data"]:
                ctx.problem(f"glued {key!r} has no text/latex")
                return []
            latex = _strip_latex(str(output["data"]["text/latex"]))
        else:
            latex = "\n".join(([argument] if argument.strip() else []) + content)
        number = ctx.refs.equation(label) if label else None
        if label and number is None:
            ctx.problem(f"no number for the equation {label!r}")
        return _display_math(latex, number, nowrap="nowrap" in options)
    if name in ("glue", "glue:", "glue:any", "glue:figure", "glue:md"):
        output, key = _glue_lookup(ctx, argument.strip())
        lines = [] if output is None else _glue_any(ctx, output, inline=False)
        if name == "glue:figure":
            caption = _convert(ctx, content, nested=True)
            number = ctx.refs.numref(label) if label else None
            words = " ".join(line.strip() for line in caption if line.strip())
            lead = f"**{number}** " if number else ""
            if lead or words:
                lines += ["", lead + words]
        return lines
    if name in ("figure", "image"):
        lines = _image(ctx, argument.strip(), options.get("alt", ""))
        if name == "figure":
            number = ctx.refs.numref(label) if label else None
            caption = _convert(ctx, content, nested=True)
            words = " ".join(line.strip() for line in caption if line.strip())
            if number or words:
                lines += ["", (f"**{number}** " if number else "") + words]
        return lines
    if name in ("exercise", "exercise-start"):
        heading = ctx.refs.exercise(label)
        title = f"{heading} ({argument.strip()})" if argument.strip() else heading
        if name == "exercise-start":
            return [f"**{title}**"]
        return _quote(title, _convert(ctx, content, nested=True))
    if name in ("solution", "solution-start"):
        target = argument.strip()
        heading = ctx.refs.exercise(target)
        title = ctx.exercise_titles.get(target) or ctx.refs.exercises.get(target, ("", ""))[1]
        title = f"Solution to {heading} ({title})" if title else f"Solution to {heading}"
        if name == "solution-start":
            return [f"**{title}**"]
        return _quote(title, _convert(ctx, content, nested=True))
    if name in ADMONITIONS:
        content = ([argument] if argument.strip() else []) + content
        return _quote(ADMONITIONS[name], _convert(ctx, content, nested=True))
    if name in BOXES:
        return _quote(_inline(ctx, argument.strip()), _convert(ctx, content, nested=True))
    if name == "div":  # a styled block (a class for the page's CSS): its content as it is
        return _convert(ctx, content, nested=True)
    if name in ("code-block", "code", "sourcecode"):
        return [f"```{argument.strip()}", *content, "```"]
    if name == "raw":
        if argument.strip() != "html":
            ctx.problem(f"a raw {argument.strip()} block is dropped")
            return []
        return content
    if name in DROPPED:
        return []
    ctx.problem(f"unknown directive {{{name}}}: kept as a block quote")
    return _quote(f"{name} {argument}".strip(), _convert(ctx, content, nested=True))


def _image(ctx: _Context, path: str, alt: str) -> list[str]:
    source = Path(ctx.refs.srcdir) / posixpath.dirname(ctx.docname) / path
    if not source.is_file():
        ctx.problem(f"image {path} not found")
        return [f"![{alt}]({path})"]
    mime = {
        "png": "image/png",
        "jpg": "image/jpeg",
        "jpeg": "image/jpeg",
        "gif": "image/gif",
        "svg": "image/svg+xml",
    }.get(source.suffix.lstrip(".").lower(), "image/png")
    data = (
        source.read_text()
        if mime == "image/svg+xml"
        else base64.b64encode(source.read_bytes()).decode()
    )
    return [f"![{alt}](attachment:{ctx.attach(mime, data)})"]


def _heading(ctx: _Context, line: str) -> str:
    """A heading numbered as the HTML numbers it ("## 4.2. The summary tables")."""
    match = HEADING.match(line)
    text = _inline(ctx, match["text"])
    if ctx.first_heading:
        ctx.first_heading = False
        number = ctx.refs.section_number(ctx.docname)
    else:
        plain = re.sub(r"[*_`$]", "", text)
        number = ctx.refs.section_number(ctx.docname, make_id(plain))
    return f"{match['marks']} {number + '. ' if number else ''}{text}"


def _deflists(lines: list[str]) -> list[str]:
    """Definition lists (``Term`` then ``: definition``) as bulleted bold terms."""
    out: list[str] = []
    for line in lines:
        if line.startswith(": ") and out and out[-1].strip() and not out[-1].startswith("- **"):
            term = out.pop()
            out.append(f"- **{term.strip()}**: {line[2:]}")
        elif line.startswith(": ") and out and out[-1].startswith("- **"):
            out.append(f"  {line[2:]}")
        else:
            out.append(line)
    return out


def _convert(ctx: _Context, lines: list[str], nested: bool = False) -> list[str]:
    """MyST markdown lines -> plain markdown lines."""
    out: list[tuple[str, bool]] = []  # (line, inside a code block: kept as it is)
    text: list[str] = []  # a run of lines outside fences, converted together

    def flush() -> None:
        if text:
            out.extend((ln, False) for ln in _deflists(_inline(ctx, "\n".join(text)).split("\n")))
            text.clear()

    i = 0
    while i < len(lines):
        line = lines[i]
        fence = FENCE.match(line)
        if fence and (fence["fence"][0] != ":" or fence["info"].startswith("{")):
            flush()
            indent, marks, info = fence["indent"], fence["fence"], fence["info"]
            closing = re.compile(rf"^[ \t]*{re.escape(marks[0])}{{{len(marks)},}}[ \t]*$")
            j = i + 1
            while j < len(lines) and not closing.match(lines[j]):
                j += 1
            inner = [
                ln[len(indent) :] if ln.startswith(indent) else ln.lstrip()
                for ln in lines[i + 1 : j]
            ]
            directive = re.match(r"^\{(?P<name>[^}]+)\}\s*(?P<argument>.*)$", info.strip())
            if directive:
                converted = _directive(ctx, directive["name"], directive["argument"], inner)
                out.extend(((indent + ln) if ln else "", False) for ln in converted)
            else:  # a code block: unchanged
                out.extend((ln, True) for ln in lines[i : j + 1])
            i = j + 1
            continue
        if TARGET_LINE.match(line) or COMMENT_LINE.match(line):
            i += 1
            continue
        if not nested and HEADING.match(line):
            flush()
            out.append((_heading(ctx, line), False))
            i += 1
            continue
        text.append(line)
        i += 1
    flush()
    cleaned: list[str] = []  # no runs of blank lines where blocks were dropped
    for line, kept in out:
        if kept or line.strip() or (cleaned and cleaned[-1].strip()):
            cleaned.append(line)
    while cleaned and not cleaned[-1].strip():
        cleaned.pop()
    while cleaned and not cleaned[0].strip():
        cleaned.pop(0)
    return cleaned


def clean_markdown(
    source: str,
    docname: str,
    refs: References,
    glue: Callable[[str, str], dict | None] | None = None,
    exercise_titles: dict[str, str] | None = None,
) -> tuple[str, dict, list[str]]:
    """(plain markdown, its attachments, the problems met) for one MyST markdown text."""
    ctx = _Context(docname, refs, glue or (lambda doc, key: None), exercise_titles or {})
    lines = _convert(ctx, source.split("\n"))
    return "\n".join(lines), ctx.attachments, ctx.problems


# --- notebooks ------------------------------------------------------------------------


def widget_png(state: dict, model_id: str) -> str | None:
    """The base64 PNG a saved widget shows, following each Stack's selected child."""
    seen = set()

    def walk(mid: str) -> str | None:
        mid = mid.removeprefix("IPY_MODEL_")
        if mid in seen or mid not in state:
            return None
        seen.add(mid)
        model = state[mid]
        values = model.get("state", {})
        if model.get("model_name") == "ImageModel" and values.get("format", "png") == "png":
            for buffer in model.get("buffers", []):
                if buffer.get("path") == ["value"] and buffer.get("encoding") == "base64":
                    return buffer["data"]
            return None
        children = values.get("children") or []
        if model.get("model_name") == "StackModel" and children:
            index = values.get("selected_index")
            children = [children[index if isinstance(index, int) else 0]]
        for child in children:
            if isinstance(child, str) and (found := walk(child)):
                return found
        return None

    return walk(model_id)


def _exercise_titles(markdown: list[str]) -> dict[str, str]:
    titles = {}
    for source in markdown:
        for match in re.finditer(
            r"^[ \t]*(?:`{3,}|:{3,})\{exercise(?:-start)?\}[ \t]*(?P<title>[^\n]*)\n"
            r"(?:[ \t]*:[\w-]+:[^\n]*\n)*?[ \t]*:label:[ \t]*(?P<label>\S+)",
            source,
            re.MULTILINE,
        ):
            titles[match["label"]] = match["title"].strip()
    return titles


def _added(cell, role: str):
    cell.metadata[ADDED] = {"added": role}
    return cell


def how_to_run(
    title: str, project: str, drawing: bool, widgets: bool, animations: bool, standin: bool
) -> str:
    """The first markdown cell: what this notebook is and how to run it."""
    extra = "[viz]" if drawing else ""
    what = (
        " with its `viz` extra (matplotlib and ipywidgets, for the figures and widgets),"
        if drawing
        else ""
    )
    lines = [
        f"This is *{title}* from *{project}*, as executed when the book was built: its",
        "outputs, and the numbers in its text, are from that run.",
        "",
        f"**To run it**, install the book's library, `dragon_lib`,{what}",
        "from a copy of the book's repository (the folder that holds `pyproject.toml`):",
        "",
        "```bash",
        f'pip install "path/to/the/repository{extra}"',
        "```",
        "",
        "In Colab, upload the repository as a zip file and run `!unzip repository.zip` and",
        f"`!pip install \"./repository{extra}\"` in a cell (with your zip's and folder's names).",
        "The notebook needs nothing else from the repository. Run the cells from the top: each",
        "uses the results of the ones before it.",
    ]
    notes = []
    if standin:
        notes.append(
            "The first code cell lets the notebook run without myst-nb: it stands in for"
            " `myst_nb.glue`, with which the book keeps the numbers its text quotes."
        )
    if widgets or animations:
        shown = " and ".join(
            ["the widgets, saved with every state,"] * widgets + ["the animations"] * animations
        )
        notes.append(
            f"In JupyterLab {shown} work once the notebook is trusted (*Trust Notebook* in"
            " the command palette), without running a cell."
            + (
                " Before that, or where a saved widget cannot be shown, each widget shows"
                " a picture of its first state; running its cell makes a live one."
                if widgets
                else ""
            )
        )
    if notes:
        lines += ["", " ".join(notes)]
    return "\n".join(("> " + line).rstrip() for line in lines)


def clean_notebook(
    notebook: nbformat.NotebookNode,
    docname: str,
    refs: References,
    glue: Callable[[str, str], dict | None] | None = None,
) -> tuple[nbformat.NotebookNode, list[str]]:
    """The executed notebook of ``docname``, readable in plain Jupyter; and the problems.

    ``glue(docname, key)`` returns a glued output (myst-nb's glue data); ``refs`` resolves
    cross-references. The code cells and their outputs are the executed ones (a widget's
    output gains an ``image/png`` of its state); markdown cells are converted, figure
    captions added under their cells, and a first cell (and, if needed, a stand-in for
    ``myst_nb.glue``) put at the top.
    """
    nb = copy.deepcopy(notebook)
    for key in ("jupytext", "source_map"):
        nb.metadata.pop(key, None)
    state = nb.metadata.get("widgets", {}).get(WIDGET_STATE, {}).get("state", {})
    titles = _exercise_titles([c.source for c in nb.cells if c.cell_type == "markdown"])
    ctx = _Context(docname, refs, glue or (lambda doc, key: None), titles)
    cells = []
    widgets = animations = False
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            ctx.attachments = {}
            cell.source = "\n".join(_convert(ctx, cell.source.split("\n")))
            if ctx.attachments:
                cell.attachments = ctx.attachments
            if cell.source.strip():
                cells.append(cell)
            continue
        if cell.cell_type != "code":
            cells.append(cell)
            continue
        tags = set(cell.metadata.get("tags", []))
        hidden = cell.metadata.setdefault("jupyter", {})
        if tags & {"remove-cell", "remove-input", "hide-input", "hide-cell"}:
            hidden["source_hidden"] = True
        if tags & {"remove-cell", "remove-output", "hide-output", "hide-cell"}:
            if cell.outputs:
                hidden["outputs_hidden"] = True
        if not hidden:
            del cell.metadata["jupyter"]
        for output in cell.outputs:
            data = output.get("data", {})
            if WIDGET_VIEW in data and "image/png" not in data:
                widgets = True
                png = widget_png(state, data[WIDGET_VIEW].get("model_id", ""))
                if png:
                    data["image/png"] = png
            html = data.get("text/html", "")
            if "<script" in ("".join(html) if isinstance(html, list) else html):
                animations = True
        cells.append(cell)
        figure = cell.metadata.get("mystnb", {}).get("figure", {})
        if figure.get("caption") or figure.get("name"):
            number = refs.numref(figure["name"]) if figure.get("name") else None
            caption = "\n".join(
                _convert(ctx, str(figure.get("caption", "")).split("\n"), nested=True)
            )
            text = " ".join(part for part in ((f"**{number}**" if number else ""), caption) if part)
            cells.append(_added(nbformat.v4.new_markdown_cell(text), "caption"))
    code = "\n".join(c.source for c in cells if c.cell_type == "code")
    standin = re.search(r"^\s*(?:from\s+myst_nb\s+import|import\s+myst_nb)\b", code, re.MULTILINE)
    title = refs.doc(docname) or docname
    head = [
        _added(
            nbformat.v4.new_markdown_cell(
                how_to_run(
                    title,
                    refs.project,
                    bool(DRAWING.search(code)),
                    widgets,
                    animations,
                    bool(standin),
                )
            ),
            "how-to-run",
        )
    ]
    if standin:
        head.append(_added(nbformat.v4.new_code_cell(GLUE_STANDIN.rstrip("\n")), "glue-stand-in"))
    nb.cells = head + cells
    for n, cell in enumerate(nb.cells):  # the added cells need ids (nbformat 4.5)
        if not cell.get("id"):
            cell["id"] = f"dragon-{n}"
    nbformat.validate(nb)
    return nb, ctx.problems


def glue_reader(folder: Path):
    """``glue(docname, key)`` reading myst-nb's ``<docname>.glue.json`` files in ``folder``.

    A glue file older than its notebook is stale (myst-nb writes none for a page that no
    longer glues) and is ignored.
    """
    cache: dict[str, dict] = {}

    def glue(docname: str, key: str) -> dict | None:
        if docname not in cache:
            path = Path(folder) / (docname + ".glue.json")
            notebook = Path(folder) / (docname + ".ipynb")
            fresh = path.is_file() and (
                not notebook.is_file() or path.stat().st_mtime >= notebook.stat().st_mtime - 1
            )
            cache[docname] = json.loads(path.read_text(encoding="utf-8")) if fresh else {}
        return cache[docname].get(key)

    return glue


def has_code(notebook: nbformat.NotebookNode) -> bool:
    return any(c.cell_type == "code" and c.source.strip() for c in notebook.cells)


def convert(
    executed: Path, docname: str, refs: References, folder: Path
) -> tuple[nbformat.NotebookNode, list[str]] | None:
    """The cleaned notebook of one executed notebook, or None if it has no code.

    ``folder`` is myst-nb's output folder (``jupyter_execute``), which holds the glue
    data of every page.
    """
    notebook = nbformat.read(executed, as_version=4)
    if not has_code(notebook):
        return None
    return clean_notebook(notebook, docname, refs, glue_reader(folder))


def write(notebook: nbformat.NotebookNode, target: Path) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.with_suffix(".ipynb.partial")
    nbformat.write(notebook, partial)
    partial.replace(target)
    return target


def convert_build(build: Path = ROOT / "_build", out: Path | None = None) -> dict[str, Path]:
    """Every executed notebook of an existing build, cleaned into ``out`` (a dry run)."""
    build = Path(build)
    executed = build / "jupyter_execute"
    out = Path(out) if out else build / "html" / FOLDER
    refs = load_references(build / ".doctrees")
    written = {}
    for path in sorted(executed.rglob("*.ipynb")):
        docname = path.relative_to(executed).with_suffix("").as_posix()
        result = convert(path, docname, refs, executed)
        if result is None:
            continue
        notebook, problems = result
        for problem in problems:
            print(f"notebooks: {docname}: {problem}", file=sys.stderr)
        written[docname] = write(notebook, out / (docname + ".ipynb"))
    return written


# --- Sphinx ---------------------------------------------------------------------------


_REFERENCES: dict[int, References] = {}


def _executed_folder(app) -> Path:
    config = getattr(app.env, "mystnb_config", None)
    folder = getattr(config, "output_folder", None)
    return Path(folder) if folder else Path(app.outdir).parent / "jupyter_execute"


def _page_context(app, pagename, templatename, context, doctree) -> None:
    """Write the page's cleaned notebook and list it in the page's download menu."""
    if app.builder.format != "html" or doctree is None:
        return
    executed = _executed_folder(app) / (pagename + ".ipynb")
    if not executed.is_file():
        return
    from sphinx.util import logging

    logger = logging.getLogger(__name__)
    refs = _REFERENCES.get(id(app.env))
    if refs is None:  # once a process: the environment does not change while writing
        refs = _REFERENCES[id(app.env)] = References.from_env(app.env)
    result = convert(executed, pagename, refs, _executed_folder(app))
    if result is None:
        return
    notebook, problems = result
    for problem in problems:
        logger.warning(f"notebooks: {problem}", location=pagename)
    target = write(notebook, Path(app.outdir) / FOLDER / (pagename + ".ipynb"))
    entry = {
        "type": "link",
        "url": context["pathto"](target.relative_to(app.outdir).as_posix(), 1),
        "text": ".ipynb",
        "icon": "fas fa-code",
        "tooltip": "Download the executed notebook (Jupyter, Colab)",
        "label": "download-notebook-button",
    }
    for group in context.get("header_buttons", []):
        if group.get("label") == "download-buttons":
            # the cleaned notebook replaces the theme's; where the page's source is itself
            # a notebook (the test command builds from the notebooks nbmake executed), the
            # source's raw .ipynb goes too: one notebook to download, as in the book's build
            buttons = [
                b
                for b in group["buttons"]
                if b.get("label") != entry["label"]
                and not (b.get("label") == "download-source-button" and b.get("text") == ".ipynb")
            ]
            group["buttons"] = [entry, *buttons]
            break


def setup(app):
    # after sphinx-book-theme's add_header_buttons (priority 501) built the dropdown
    app.connect("html-page-context", _page_context, priority=510)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


if __name__ == "__main__":
    arguments = sys.argv[1:]
    for name, path in convert_build(*map(Path, arguments)).items():
        print(f"{name}: {path}")
