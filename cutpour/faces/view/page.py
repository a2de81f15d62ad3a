"""One HTML page from its data and the bundled assets: everything inlined, so the page opens
from a file URL with no network."""

from __future__ import annotations

import html
import json
import math
from functools import lru_cache
from importlib import resources
from pathlib import Path

__all__ = ["page_html", "write_page", "read_json", "read_json_lines"]

#: The scripts every page carries, in order, before its own.
LIBRARIES = ("chart.umd.min.js", "common.js")


@lru_cache(maxsize=None)
def asset(name: str) -> str:
    return resources.files("cutpour.faces.view").joinpath("assets", name).read_text(encoding="utf-8")


def _text(path: Path, what: str) -> str:
    from cutpour.errors import InputError

    try:
        return path.read_text()
    except UnicodeDecodeError:
        raise InputError(f"{path}: not {what}: not text") from None


def _object(text: str, path: Path, line: int | None, what: str, keys: tuple[str, ...]) -> dict:
    """The JSON object ``text`` (the whole file, or its ``line``) holds, with ``keys``; an
    InputError naming the file and the line when it is not one."""
    from cutpour.errors import InputError

    where = str(path) if line is None else f"{path}:{line}"
    try:
        value = json.loads(text)
    except json.JSONDecodeError as error:
        at = f":{error.lineno}:{error.colno}" if line is None else f":{error.colno}"
        raise InputError(f"{where}{at}: not {what}: {error.msg}") from None
    if not isinstance(value, dict):
        raise InputError(f"{where}: not {what}: not a JSON object")
    missing = [k for k in keys if k not in value]
    if missing:
        raise InputError(f"{where}: not {what}: no " + ", ".join(missing))
    return value


def read_json(path: Path, what: str, keys: tuple[str, ...] = ()) -> dict:
    """A JSON object from ``path`` that has ``keys``; an InputError naming the file, the line
    and what is wrong when it is not one (a file cut short, a file of something else)."""
    return _object(_text(path, what), path, None, what, keys)


def read_json_lines(path: Path, what: str, keys: tuple[str, ...]) -> list[dict]:
    """The JSON objects of ``path``, one a line, each with ``keys``; an InputError naming the
    first line that is not one."""
    return [_object(line, path, number, what, keys)
            for number, line in enumerate(_text(path, what).splitlines(), 1) if line.strip()]


def _script(text: str) -> str:
    return "<script>\n" + text.replace("</script", "<\\/script") + "\n</script>"


def _clean(value):
    """JSON that a browser parses: NaN and infinities (which report.json may hold) as null."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def page_html(title: str, script: str, data: dict) -> str:
    """A page titled ``title`` whose script ``script`` (an asset) draws ``data``."""
    payload = json.dumps(_clean(data), separators=(",", ":"), allow_nan=False).replace("<", "\\u003c")
    return "\n".join([
        "<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(title)}</title>", "<style>", asset("view.css"), "</style>", "</head>",
        '<body><main id="page"></main>',
        f'<script type="application/json" id="data">{payload}</script>',
        *(_script(asset(name)) for name in (*LIBRARIES, script)),
        "</body>", "</html>", ""])


def write_page(path: Path, title: str, script: str, data: dict) -> Path:
    path.write_text(page_html(title, script, data), encoding="utf-8")
    return path
