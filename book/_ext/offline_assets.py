"""The book's JavaScript and fonts, served from the book itself (no CDN).

The built HTML needs four npm packages in the browser: MathJax (the maths), RequireJS and
the ipywidgets HTML manager (the widgets' initial state), and Font Awesome 4 (the icons of
matplotlib's animation players). This Sphinx extension

1. fetches them once from the npm registry at the pinned versions below, checks each
   tarball against its registry integrity hash (sha512) and unpacks the files the pages
   use into ``.vendor/`` (ignored by git and by the book's sources);
2. serves that folder as static files (``_static/vendor/...``), so MathJax, RequireJS and
   the widget manager load from the book (``_config.yml`` points ``mathjax_path`` and
   ``nb_ipywidgets_js`` there);
3. on every page, points matplotlib's Font Awesome link (its animation HTML links a CDN)
   at the local copy and drops sphinx-thebe's scripts (the book has no live-code button;
   they name a CDN);
4. after the build, fails if any page still loads a script, stylesheet, image or frame
   from the network.

``python book/_ext/offline_assets.py`` fetches without building.
"""

from __future__ import annotations

import base64
import hashlib
import io
import re
import shutil
import sys
import tarfile
import urllib.request
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parents[2]
VENDOR = ROOT / ".vendor"  # .vendor/static/vendor/<name>/... -> _static/vendor/<name>/...
REGISTRY = "https://registry.npmjs.org"


class Package(NamedTuple):
    name: str  # npm name
    version: str
    integrity: str  # the registry's dist.integrity for this version
    folder: str  # under _static/vendor/
    keep: str  # the part of the tarball to unpack (a prefix under package/)
    skip: str = ""  # a regular expression: files below ``keep`` the pages never load


PACKAGES = (
    Package(
        "mathjax",
        "3.2.2",
        "sha512-Bt+SSVU8eBG27zChVewOicYs7Xsdt40qm4+UpHyX7k0/O9NliPc+x77k1/FEsPsjKPZGJvtRZM1vO+geW0OhGw==",
        "mathjax",
        "es5/",
        r"^(tex-svg|tex-mml-svg|tex-chtml-full|tex-chtml\.|tex-svg-full|mml-|output/svg)",
    ),
    Package(
        "@jupyter-widgets/html-manager",
        "1.0.15",
        "sha512-5thBIV6ymNgmPVOHvzx+gGy8ZSKmSazhtGw4/c4xJDVzRhG9PTeQsRjF3FUTopvFi//SABeNz1yp47bCrJ3CQA==",
        "html-manager",
        "dist/",
        r"^(embed\.js|libembed-amd\.js)",
    ),
    Package(
        "requirejs",
        "2.3.7",
        "sha512-DouTG8T1WanGok6Qjg2SXuCMzszOo0eHeH9hDZ5Y4x8Je+9JB38HdTLT4/VA8OaUhBa0JPVHJ0pyBkM1z+pDsw==",
        "requirejs",
        "require.js",
    ),
    Package(
        "font-awesome",
        "4.7.0",
        "sha512-U6kGnykA/6bFmg1M/oT9EkFeIYv7JlX3bozwQJWiiLz6L0w3F5vBVPxHlwyX/vtNq1ckcpRKOB9f2Qal/VtFpg==",
        "font-awesome",
        "",
        r"^(less|scss)/",
    ),
)

FONT_AWESOME_CSS = "vendor/font-awesome/css/font-awesome.min.css"  # under _static
_CDN_FONT_AWESOME = re.compile(
    r"https://maxcdn\.bootstrapcdn\.com/font-awesome/[0-9.]+/css/font-awesome\.min\.css"
)
# src= / href= of the elements that make a browser fetch (a link to a web page is fine)
_NETWORK_LOAD = re.compile(
    r"<(?:script|img|iframe|source|video|audio|link\b[^>]*\brel=\"?(?:stylesheet|preload|icon|modulepreload))"
    r"\b[^>]*?\b(?:src|href)=[\"']?((?:https?:)?//[^\"' >]+)",
    re.IGNORECASE,
)


def _stamp(package: Package) -> Path:
    return VENDOR / "static" / "vendor" / package.folder / f".{package.version}"


def _download(package: Package) -> bytes:
    scope_free = package.name.split("/")[-1]
    url = f"{REGISTRY}/{package.name}/-/{scope_free}-{package.version}.tgz"
    try:
        with urllib.request.urlopen(url, timeout=120) as response:
            data = response.read()
    except OSError as error:
        raise RuntimeError(
            f"offline_assets: cannot fetch {package.name}@{package.version} from {url}: {error}. "
            "The book's build fetches its JavaScript once (into .vendor/); it needs the npm "
            "registry the first time."
        ) from error
    algorithm, expected = package.integrity.split("-", 1)
    digest = base64.b64encode(hashlib.new(algorithm, data).digest()).decode()
    if digest != expected:
        raise RuntimeError(
            f"offline_assets: {package.name}@{package.version} from {url} does not match its "
            f"pinned integrity ({package.integrity}); got {algorithm}-{digest}"
        )
    return data


def fetch(packages=PACKAGES, log=print) -> Path:
    """Fetch and unpack every package not yet in ``.vendor/``; return the static folder."""
    for package in packages:
        if _stamp(package).exists():
            continue
        log(f"offline_assets: fetching {package.name}@{package.version} from the npm registry")
        target = VENDOR / "static" / "vendor" / package.folder
        shutil.rmtree(target, ignore_errors=True)
        prefix = "package/" + package.keep
        with tarfile.open(fileobj=io.BytesIO(_download(package)), mode="r:gz") as tar:
            for member in tar.getmembers():
                if not member.isfile() or not member.name.startswith(prefix):
                    continue
                # a folder's files keep their paths below it; a single file keeps its name
                relative = member.name[len(prefix) :] or Path(member.name).name
                if relative.endswith(".map") or (package.skip and re.match(package.skip, relative)):
                    continue  # source maps and unused bundles
                destination = target / relative
                destination.parent.mkdir(parents=True, exist_ok=True)
                destination.write_bytes(tar.extractfile(member).read())
        _stamp(package).write_text(f"{package.name}@{package.version} {package.integrity}\n")
    return VENDOR / "static"


def network_loads(html: str) -> list[str]:
    """The URLs a page would fetch from the network (scripts, stylesheets, images, frames)."""
    return _NETWORK_LOAD.findall(html)


# --- Sphinx ---------------------------------------------------------------------------


def _builder_inited(app) -> None:
    from sphinx.util import logging

    static = fetch(log=logging.getLogger(__name__).info)
    app.config.html_static_path.append(str(static))


def _page_context(app, pagename, templatename, context, doctree) -> None:
    body = context.get("body")
    if body and _CDN_FONT_AWESOME.search(body):
        local = context["pathto"]("_static/" + FONT_AWESOME_CSS, 1)
        context["body"] = _CDN_FONT_AWESOME.sub(local, body)
    scripts = context.get("script_files")
    if scripts:  # sphinx-thebe: a CDN address in an inline script, and its loader
        context["script_files"] = [
            js
            for js in scripts
            if "THEBE_JS_URL" not in (getattr(js, "attributes", {}).get("body") or "")
            and "sphinx-thebe.js" not in str(js)
        ]
    styles = context.get("css_files")
    if styles:
        context["css_files"] = [css for css in styles if "thebe.css" not in str(css)]


def _build_finished(app, exception) -> None:
    if exception is not None or app.builder.format != "html":
        return
    from sphinx.util import logging

    logger = logging.getLogger(__name__)
    outdir = Path(app.outdir)
    for page in sorted(outdir.rglob("*.html")):
        for url in network_loads(page.read_text(encoding="utf-8")):
            logger.warning(
                f"offline_assets: {page.relative_to(outdir)} loads {url} from the network"
            )


def setup(app):
    app.connect("builder-inited", _builder_inited)
    app.connect("html-page-context", _page_context, priority=900)
    app.connect("build-finished", _build_finished)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


if __name__ == "__main__":
    print(fetch(), file=sys.stderr)
