"""MkDocs hook: a bracket after a bracket is text, as in CommonMark.

The docstrings write a vector and then its units, ``eta(0) = [x, y, psi] [m, m, rad]``.
Python-Markdown follows the original Markdown.pl and reads ``[text] [id]`` (one space or a
line break between the brackets) as a reference link to ``id``; mkdocs-autorefs then looks
for a page anchor ``m, m, rad`` and ``mkdocs build --strict`` fails. CommonMark allows no
space there, so this hook makes the site read such a second bracket as the text it is. A
reference link written without the space (``[Result][auvtrack.sim.Result]``) still links.
"""

from __future__ import annotations

import re

from markdown import Extension, Markdown
from markdown.inlinepatterns import InlineProcessor
from mkdocs.plugins import event_priority

# a bracketed group right after "] " or "]\n": units, a shape, a range
SECOND_BRACKET = r"(?<=\][ \n])\[[^\[\]\n]*\]"


class _Text(InlineProcessor):
    """Keep the match as plain text, out of reach of the link processors."""

    def handleMatch(self, m: re.Match[str], data: str) -> tuple[str, int, int]:  # noqa: N802
        return m.group(0), m.start(0), m.end(0)


class SecondBracketIsText(Extension):
    """Register :class:`_Text` before Python-Markdown's and autorefs' reference links."""

    def extendMarkdown(self, md: Markdown) -> None:  # noqa: N802
        # 'reference' is 170 and autorefs 168: a higher priority runs first; 'backtick'
        # (190) and 'escape' (180) still run before, so code spans are untouched
        md.inlinePatterns.register(_Text(SECOND_BRACKET, md), "second-bracket-is-text", 175)


@event_priority(100)  # before mkdocstrings reads the extension list for its docstrings
def on_config(config):
    config.markdown_extensions.append(SecondBracketIsText())
    return config
