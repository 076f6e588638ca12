"""The report's index.html in a real browser (issue 16, part 3).

Builds the paper-vs-baseline report with the ferrolink binary (FERROLINK_BIN, else the
debug one cargo builds), opens it from file:// in headless Chromium and checks that every
figure loaded, every table rendered and the console stayed clean; writes a full-page
screenshot to BROWSER_TEST_OUT (default target/browser-test/). The doctored-copy tests
show the checker fails when a figure or a table is broken.

    apt-get install -y chromium chromium-driver
    python3 -m pip install selenium pytest
    FERROLINK_BIN=target/debug/ferrolink python3 -m pytest -p no:cacheprovider -v tests/browser
"""
import base64
import os
import re
import shutil
import struct
from pathlib import Path

import pytest

import report_page as rp

#: Where the report, its doctored copies and the screenshot go.
OUT = Path(os.environ.get("BROWSER_TEST_OUT", rp.ROOT / "target" / "browser-test"))

#: Each figure is embedded as one data: URI; the doctored copies rewrite them.
DATA_IMG = re.compile(r'src="data:image/png;base64,([A-Za-z0-9+/=]*)"')


@pytest.fixture(scope="module")
def report():
    """The report folder, built once for this module."""
    return rp.build_report(rp.ferrolink_bin(), OUT)


@pytest.fixture(scope="module")
def browser():
    """One headless Chromium for every test of the module."""
    driver = rp.open_browser()
    yield driver
    driver.quit()


def png_size(path):
    """(width, height) from a PNG's IHDR chunk."""
    head = Path(path).read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", head[16:24])


def doctored(report, name, edit):
    """A copy of the report folder whose index.html went through `edit`; returns the
    copied index.html. The figures' PNG files are copied too, so only the edit differs."""
    copy = OUT / name
    if copy.exists():
        shutil.rmtree(copy)
    shutil.copytree(report, copy)
    page = copy / "index.html"
    html = page.read_text(encoding="utf-8")
    changed = edit(html)
    assert changed != html, f"the {name} edit changed nothing: has index.html changed shape?"
    page.write_text(changed, encoding="utf-8")
    return page


def test_every_figure_loads_and_every_table_renders(report, browser):
    page = report / "index.html"
    facts, problems = rp.check_page(browser, page.as_uri())
    assert not problems, f"{page} in Chromium:\n  " + "\n  ".join(problems)

    # Every figure the report wrote is on the page, and nothing else.
    pngs = sorted(report.glob("*.png"))
    assert len(pngs) >= 10, f"the paper-vs-baseline report wrote only {len(pngs)} figures"
    assert len(facts["images"]) == len(pngs), (
        f"{len(pngs)} PNGs in {report} but {len(facts['images'])} <img> on the page")
    # Each embedded image is its PNG file byte for byte (the page embeds the figures in
    # the order the files sort, fig04 ... fig18), and the browser decodes it to that size.
    embedded = DATA_IMG.findall(page.read_text(encoding="utf-8"))
    for k, (data, png) in enumerate(zip(embedded, pngs)):
        assert base64.b64decode(data, validate=True) == png.read_bytes(), (
            f"image {k}'s data: URI is not {png.name} byte for byte")
    for img, png in zip(facts["images"], pngs):
        assert (img["naturalWidth"], img["naturalHeight"]) == png_size(png), (
            f"image {img['index']} ({img['alt']!r}) decodes to "
            f"{img['naturalWidth']}x{img['naturalHeight']}, {png.name} is {png_size(png)}")
    # The RMSE table and the summary table, both runs side by side.
    assert [t["heading"] for t in facts["tables"]] == [
        "Tracking and estimation errors (RMSE)", "Summary"]
    assert facts["tables"][0]["bodyRows"] >= 6, facts["tables"][0]
    assert facts["tables"][1]["bodyRows"] >= 5, facts["tables"][1]
    assert facts["title"].startswith("ferrolink report: "), facts["title"]

    shot = OUT / "index.png"
    width, height = rp.screenshot_full_page(browser, shot)
    assert png_size(shot) == (width, height), f"{shot} is {png_size(shot)}, page {width}x{height}"
    # Full page: far taller than the window (eleven figures stacked).
    assert height > 4 * rp.WINDOW[1], f"the screenshot is {width}x{height}: not the full page?"


def test_checker_flags_a_broken_image_in_a_doctored_copy(report, browser):
    # Figure 0 points at a file that is not there, figure 1's data is not a PNG. (A PNG
    # cut short is not "broken" to a browser: it decodes the rows it has, naturalWidth
    # stays set. The byte-for-byte check of the main test covers that case.)
    def edit(html):
        m = DATA_IMG.findall(html)
        assert len(m) >= 2, "the page embeds fewer than two figures"
        html = html.replace(f'src="data:image/png;base64,{m[0]}"', 'src="fig_missing.png"', 1)
        garbage = base64.b64encode(b"this is no PNG at all").decode()
        return html.replace(m[1], garbage, 1)

    page = doctored(report, "doctored-image", edit)
    facts, problems = rp.check_page(browser, page.as_uri())
    broken = [p for p in problems if p.startswith("image ") and "did not load" in p]
    assert [p.split(" (")[0] for p in broken] == ["image 0", "image 1"], problems
    assert "fig_missing.png" in broken[0], broken[0]
    # The missing file is also a failed request in the console.
    assert any(p.startswith("console error:") and "fig_missing.png" in p for p in problems), problems
    # The other figures still load: the checker names only the broken ones.
    assert len(facts["images"]) - len(broken) >= 8


def test_checker_flags_an_empty_and_a_hidden_table_in_a_doctored_copy(report, browser):
    # The first table loses its body rows; the second is not drawn at all.
    def edit(html):
        html = re.sub(r"<tbody>.*?</tbody>", "<tbody></tbody>", html, count=1, flags=re.S)
        i = html.index("<table>", html.index("</table>"))
        return html[:i] + '<table style="display:none">' + html[i + len("<table>"):]

    page = doctored(report, "doctored-table", edit)
    _, problems = rp.check_page(browser, page.as_uri())
    assert problems == [
        "table 0 (under 'Tracking and estimation errors (RMSE)') has no body rows (1 rows in all)",
        "table 1 (under 'Summary') is drawn 0x0 px",
    ], problems
