"""Helpers for the browser test of the report page (issue 16, part 3): build a report with
the ferrolink binary, open a page in headless Chromium through ChromeDriver (Python
selenium), check that every figure loaded and every table rendered with no console error,
and take a full-page screenshot.

The checker (`check_page`) returns a list of problems, each one sentence naming the
element and what is wrong, so a failing test says what broke rather than "False".
"""
import base64
import json
import os
import shutil
import subprocess
from pathlib import Path

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

#: The repository root: this file is tests/browser/report_page.py.
ROOT = Path(__file__).resolve().parents[2]

#: Debian's packages `chromium` and `chromium-driver` put them here; CHROMIUM_BIN and
#: CHROMEDRIVER_BIN override.
CHROMIUM = os.environ.get("CHROMIUM_BIN", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("CHROMEDRIVER_BIN", "/usr/bin/chromedriver")

#: Width of the browser window: wider than the page's 1280 px column, so the layout is
#: the desktop one.
WINDOW = (1400, 1000)


def ferrolink_bin():
    """The ferrolink binary: FERROLINK_BIN when set, else the one `cargo build -p
    ferrolink-tools` leaves (a no-op after the README's `cargo test --workspace`), located
    from cargo's own build messages so CARGO_TARGET_DIR and profiles are respected."""
    given = os.environ.get("FERROLINK_BIN")
    if given:
        path = Path(given)
        if not path.is_absolute():
            path = ROOT / path
        if not path.is_file():
            raise FileNotFoundError(f"FERROLINK_BIN={given}: no such file")
        return path
    out = subprocess.run(
        ["cargo", "build", "-q", "-p", "ferrolink-tools", "--bin", "ferrolink",
         "--message-format=json-render-diagnostics"],
        cwd=ROOT, check=True, stdout=subprocess.PIPE, text=True,
    ).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") \
                and msg["target"]["name"] == "ferrolink":
            return Path(msg["executable"])
    raise RuntimeError("cargo build -p ferrolink-tools named no ferrolink executable")


def run_ferrolink(binary, *args):
    """Runs `ferrolink ARGS` from the repository root; raises with its output on failure."""
    p = subprocess.run([str(binary), *map(str, args)], cwd=ROOT,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"ferrolink {' '.join(map(str, args))} exited {p.returncode}:\n{p.stdout}")
    return p.stdout


def build_report(binary, work, stop=30):
    """Flies the paper loop and the PID baseline on the Lissajous trajectory for `stop`
    seconds (past the 20 s ascent, so every after-ascent metric exists) and writes the
    comparison report to WORK/report. Returns the report folder."""
    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    a, b, out = work / "paper.mcap", work / "baseline.mcap", work / "report"
    run_ferrolink(binary, "run", "diagrams/paper_lissajous.yaml", "--stop", stop, "--out", a)
    run_ferrolink(binary, "run", "diagrams/baseline_lissajous.yaml", "--stop", stop, "--out", b)
    if out.exists():
        shutil.rmtree(out)
    run_ferrolink(binary, "report", a, "--vs", b, "--out", out)
    return out


def open_browser():
    """Headless Chromium under ChromeDriver, with the browser's console kept for
    `console_errors`. Both binaries are named, so selenium never looks for (or tries to
    download) a driver of its own."""
    for path in (CHROMIUM, CHROMEDRIVER):
        if not Path(path).is_file():
            raise FileNotFoundError(
                f"{path} is missing: apt-get install -y chromium chromium-driver")
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu",
                "--disable-dev-shm-usage", "--hide-scrollbars",
                f"--window-size={WINDOW[0]},{WINDOW[1]}"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=opts)


#: Runs in the page once it has loaded: what each <img> and <table> looks like to the
#: browser. `complete` with `naturalWidth` 0 is how a browser marks a broken image.
_FACTS = """
const box = e => { const r = e.getBoundingClientRect(); return [r.width, r.height]; };
return {
  title: document.title,
  images: Array.from(document.images, (img, i) => ({
    index: i,
    alt: img.alt,
    src: img.src.startsWith('data:') ? img.src.slice(0, 40) + '...' : img.src,
    complete: img.complete,
    naturalWidth: img.naturalWidth,
    naturalHeight: img.naturalHeight,
    size: box(img),
  })),
  tables: Array.from(document.querySelectorAll('table'), (t, i) => ({
    index: i,
    heading: (t.previousElementSibling && t.previousElementSibling.tagName === 'H2')
      ? t.previousElementSibling.textContent : '',
    rows: t.rows.length,
    bodyRows: t.tBodies.length ? t.tBodies[0].rows.length : 0,
    emptyCells: Array.from(t.querySelectorAll('td')).filter(c => c.textContent.trim() === '').length,
    cells: t.querySelectorAll('td').length,
    size: box(t),
  })),
};
"""


def page_facts(driver):
    """The figures and tables of the loaded page as the browser sees them."""
    return driver.execute_script(_FACTS)


def console_errors(driver):
    """The browser console's errors (level SEVERE) since the last call."""
    return [e["message"] for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


def check_page(driver, url):
    """Loads URL and returns (facts, problems): every <img> must have loaded (complete,
    naturalWidth > 0) and be drawn at a non-zero size, every <table> must have body rows
    and a non-zero rendered size, and the console must hold no error. An empty list of
    problems means the page is fine; each problem is a sentence naming the element."""
    console_errors(driver)  # drop anything from an earlier page
    driver.get(url)  # returns once the load event fired: data: images are decoded by then
    facts = page_facts(driver)
    problems = []
    if not facts["images"]:
        problems.append("the page has no <img>")
    for img in facts["images"]:
        name = f"image {img['index']} ({img['alt']!r}, src {img['src']})"
        if not img["complete"] or img["naturalWidth"] <= 0 or img["naturalHeight"] <= 0:
            problems.append(
                f"{name} did not load: complete={img['complete']}, "
                f"naturalWidth={img['naturalWidth']}, naturalHeight={img['naturalHeight']}")
        elif img["size"][0] <= 0 or img["size"][1] <= 0:
            problems.append(f"{name} loaded but is drawn {img['size'][0]}x{img['size'][1]} px")
    if not facts["tables"]:
        problems.append("the page has no <table>")
    for t in facts["tables"]:
        name = f"table {t['index']} (under {t['heading']!r})"
        if t["bodyRows"] == 0:
            problems.append(f"{name} has no body rows ({t['rows']} rows in all)")
        if t["size"][0] <= 0 or t["size"][1] <= 0:
            problems.append(f"{name} is drawn {t['size'][0]}x{t['size'][1]} px")
    for msg in console_errors(driver):
        problems.append(f"console error: {msg}")
    return facts, problems


def screenshot_full_page(driver, path):
    """Writes a PNG of the whole page, not only the window, through the DevTools
    protocol (selenium's Chrome driver has no full-page screenshot of its own).
    Returns the page's (width, height) in CSS pixels."""
    metrics = driver.execute_cdp_cmd("Page.getLayoutMetrics", {})
    size = metrics.get("cssContentSize") or metrics["contentSize"]
    width, height = int(size["width"]), int(size["height"])
    shot = driver.execute_cdp_cmd("Page.captureScreenshot", {
        "format": "png",
        "captureBeyondViewport": True,
        "clip": {"x": 0, "y": 0, "width": width, "height": height, "scale": 1},
    })
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_bytes(base64.b64decode(shot["data"]))
    return width, height
