"""MkDocs hook: read the docstrings' markup as their authors meant it.

Two habits of the docstrings differ from the Markdown this site renders:

- **A vector and then its units**, ``eta(0) = [x, y, psi] [m, m, rad]``. Python-Markdown
  follows the original Markdown.pl and reads ``[text] [id]`` (one space or a line break
  between the brackets) as a reference link to ``id``; mkdocs-autorefs then looks for an
  anchor ``m, m, rad`` and ``mkdocs build --strict`` fails. CommonMark allows no space
  there, so this hook reads such a second bracket as the text it is. A reference link
  written without the space (``[Result][auvtrack.sim.Result]``) still links.
- **Sphinx roles**, ``:class:`~auvtrack.sim.Result```. Markdown has none and would print
  the role; this hook shows the name as code (``Result``: a leading ``~`` keeps the last
  component, as Sphinx does).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as etree

from markdown import Extension, Markdown
from markdown.inlinepatterns import InlineProcessor
from markdown.util import AtomicString
from mkdocs.plugins import event_priority

# a bracketed group right after "] " or "]\n": units, a shape, a range
SECOND_BRACKET = r"(?<=\][ \n])\[[^\[\]\n]*\]"
# :class:`name`, :func:`~package.module.name`, ...
SPHINX_ROLE = r":(?:class|func|meth|mod|data|attr|exc|obj):`(~?)([^`\n]+)`"


class _Text(InlineProcessor):
    """Keep the match as plain text, out of reach of the link processors."""

    def handleMatch(self, m: re.Match[str], data: str) -> tuple[str, int, int]:  # noqa: N802
        return m.group(0), m.start(0), m.end(0)


class _RoleAsCode(InlineProcessor):
    """A Sphinx role becomes a code span of its target (its last part after ``~``)."""

    def handleMatch(self, m: re.Match[str], data: str) -> tuple[etree.Element, int, int]:  # noqa: N802
        name = m.group(2).rsplit(".", 1)[-1] if m.group(1) else m.group(2)
        el = etree.Element("code")
        el.text = AtomicString(name)
        return el, m.start(0), m.end(0)


class DocstringMarkup(Extension):
    """Register both processors ahead of the ones they must pre-empt."""

    def extendMarkdown(self, md: Markdown) -> None:  # noqa: N802
        # a higher priority runs first: the role before 'backtick' (190) takes its code
        # span; the bracket after 'escape' (180), before 'reference' (170) and autorefs (168)
        md.inlinePatterns.register(_RoleAsCode(SPHINX_ROLE, md), "sphinx-role-as-code", 195)
        md.inlinePatterns.register(_Text(SECOND_BRACKET, md), "second-bracket-is-text", 175)


@event_priority(100)  # before mkdocstrings reads the extension list for its docstrings
def on_config(config):
    config.markdown_extensions.append(DocstringMarkup())
    return config
