"""auvtrack.io.blocks: one list of report blocks, rendered as Markdown and as HTML."""

from __future__ import annotations

import base64

from auvtrack.io import render_html, render_markdown

BLOCKS = [
    ("h1", "Title"),
    ("h2", "A <section>"),
    ("p", "x < y & z"),
    ("ul", ["one", "two"]),
    ("table", ["name", "value"], [["a|b", "1.5"], ["c", "n/a"]]),
]


def test_markdown_of_every_kind_of_block():
    md = render_markdown(BLOCKS)
    assert md == (
        "# Title\n\n## A <section>\n\nx < y & z\n\n- one\n- two\n\n"
        "| name | value |\n|---|---|\n| a\\|b | 1.5 |\n| c | n/a |\n"
    )


def test_html_escapes_text_and_right_aligns_numbers():
    page = render_html(BLOCKS, "T & U")
    assert page.startswith("<!DOCTYPE html>") and page.endswith("</body></html>")
    assert "<title>T &amp; U</title>" in page
    assert "<h2>A &lt;section&gt;</h2>" in page
    assert "<p>x &lt; y &amp; z</p>" in page
    assert "<ul><li>one</li><li>two</li></ul>" in page
    assert '<td>a|b</td><td class="n">1.5</td>' in page
    assert '<td class="n">n/a</td>' in page  # a missing number is aligned as one


def test_images_are_linked_in_markdown_and_embedded_in_html(tmp_path):
    png = tmp_path / "fig.png"
    png.write_bytes(b"\x89PNG not really")
    blocks = [("img", png, "a caption")]
    assert render_markdown(blocks) == "![a caption](fig.png)\n"
    data = base64.b64encode(png.read_bytes()).decode("ascii")
    assert f'src="data:image/png;base64,{data}"' in render_html(blocks, "t")
    assert "<figcaption>a caption</figcaption>" in render_html(blocks, "t")
