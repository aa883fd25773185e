"""MkDocs hook: links from a page to repository files outside ``docs/``.

The reports in ``docs/`` link to files of the repository such as
``../validation/engine/README.md``. Those are not pages of the site, so MkDocs cannot
resolve them. This hook turns a relative link whose target lies outside ``docs/`` *and
exists in the repository* into inline code naming the repository path (``validation/
engine/README.md``), or into a link to the file on the repository host when ``repo_url``
is set. A link whose target does not exist is left alone, so ``mkdocs build --strict``
still fails on it.
"""

from __future__ import annotations

import re
from pathlib import Path, PurePosixPath
from typing import Any

_LINK = re.compile(r"(?<!!)\[(?P<text>[^\]]+)\]\((?P<target>[^)\s#]+)(?P<anchor>#[^)]*)?\)")


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    docs = Path(config["docs_dir"]).resolve()
    root = docs.parent
    here = (docs / page.file.src_path).parent
    repo_url = (config.get("repo_url") or "").rstrip("/")

    def replace(match: re.Match[str]) -> str:
        target = match["target"]
        if "://" in target or target.startswith(("/", "mailto:")):
            return match[0]
        path = (here / target).resolve()
        try:
            path.relative_to(docs)
            return match[0]  # a page or asset of the site: MkDocs checks it
        except ValueError:
            pass
        if not path.exists():
            return match[0]  # broken: let MkDocs report it
        rel = PurePosixPath(path.relative_to(root).as_posix())
        if repo_url:
            return f"[{match['text']}]({repo_url}/blob/main/{rel}{match['anchor'] or ''})"
        text = match["text"].strip("`")
        return f"`{text}`" if text == str(rel) else f"{match['text']} (`{rel}` in the repository)"

    return _LINK.sub(replace, markdown)
