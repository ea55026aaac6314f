"""The book's offline assets (book/_ext/offline_assets.py): what counts as a network load,
and that a tarball is refused unless it matches its pinned integrity hash."""

from __future__ import annotations

import base64
import hashlib
import io
import sys
import tarfile
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "book" / "_ext"))
import offline_assets as oa  # noqa: E402


def test_network_loads_are_scripts_styles_images_frames_not_links():
    html = """
    <script src="https://cdn.example/x.js"></script>
    <link rel="stylesheet" href="//cdn.example/y.css">
    <img alt="a" src="http://example.org/z.png">
    <iframe src="https://example.org/f"></iframe>
    <a href="https://jupytext.readthedocs.io">jupytext</a>
    <script src="../_static/vendor/mathjax/tex-mml-chtml.js"></script>
    <link rel="canonical" href="https://example.org/page">
    """
    assert oa.network_loads(html) == [
        "https://cdn.example/x.js",
        "//cdn.example/y.css",
        "http://example.org/z.png",
        "https://example.org/f",
    ]


def _tarball(files: dict[str, bytes]) -> bytes:
    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w:gz") as tar:
        for name, data in files.items():
            info = tarfile.TarInfo(name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    return buffer.getvalue()


def _serve(monkeypatch, data: bytes) -> None:
    class Response(io.BytesIO):
        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

    monkeypatch.setattr(oa.urllib.request, "urlopen", lambda url, timeout: Response(data))


def test_fetch_unpacks_only_what_the_pages_use(tmp_path, monkeypatch):
    data = _tarball(
        {
            "package/dist/a.js": b"a",
            "package/dist/a.js.map": b"m",
            "package/dist/skip.js": b"s",
            "package/README.md": b"r",
        }
    )
    integrity = "sha512-" + base64.b64encode(hashlib.sha512(data).digest()).decode()
    monkeypatch.setattr(oa, "VENDOR", tmp_path)
    _serve(monkeypatch, data)
    package = oa.Package("demo", "1.0.0", integrity, "demo", "dist/", r"^skip")
    static = oa.fetch((package,), log=lambda message: None)
    files = sorted(p.relative_to(static).as_posix() for p in static.rglob("*") if p.is_file())
    assert files == ["vendor/demo/.1.0.0", "vendor/demo/a.js"]
    # fetched once: a second call does not download
    monkeypatch.setattr(oa.urllib.request, "urlopen", lambda *a, **k: pytest.fail("fetched twice"))
    oa.fetch((package,), log=lambda message: None)


def test_fetch_refuses_a_tarball_that_does_not_match_its_pin(tmp_path, monkeypatch):
    monkeypatch.setattr(oa, "VENDOR", tmp_path)
    _serve(monkeypatch, _tarball({"package/dist/a.js": b"tampered"}))
    package = oa.Package(
        "demo", "1.0.0", "sha512-" + base64.b64encode(b"0" * 64).decode(), "demo", "dist/"
    )
    with pytest.raises(RuntimeError, match="does not match its pinned integrity"):
        oa.fetch((package,), log=lambda message: None)
    assert not (tmp_path / "static" / "vendor" / "demo" / ".1.0.0").exists()


def test_every_pin_is_a_sha512():
    for package in oa.PACKAGES:
        algorithm, digest = package.integrity.split("-", 1)
        assert algorithm == "sha512" and len(base64.b64decode(digest)) == 64, package.name
