"""The HTML pages in a real headless browser: Debian's Chromium driven by playwright (no browser of
playwright's own). Two cheap targets (figure-2.1, table-3.2) are reproduced with ``--html`` and a
dashboard is made of them; each page must load with no console error, failed request or script error,
every image must decode, and the tables must be there. A screenshot of the index page is kept in
``tests-artifacts/`` (or ``$ASEISMIC_TEST_ARTIFACTS``).

The test skips when no Chromium or no playwright is found, unless ``ASEISMIC_REQUIRE_BROWSER=1``
(``.ci/run`` sets it when it has Chromium), where it fails instead.
"""

import json
import os
import shutil
from pathlib import Path

import pytest

from aseismic.cli import main
from aseismic.report.dashboard import write_index
from aseismic.report.html import PAGE, page

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = Path(os.environ.get("ASEISMIC_TEST_ARTIFACTS", ROOT / "tests-artifacts"))
TARGETS = ("figure-2.1", "table-3.2")


def _chromium() -> str:
    found = os.environ.get("ASEISMIC_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    reason = None
    if not found:
        reason = "no Chromium on PATH (.ci/run installs Debian's chromium; set ASEISMIC_CHROMIUM to another)"
    else:
        try:
            import playwright.sync_api  # noqa: F401
        except ImportError:
            reason = "playwright is not installed (pip install -e '.[test]')"
    if reason:
        if os.environ.get("ASEISMIC_REQUIRE_BROWSER") == "1":
            pytest.fail(f"browser test required but {reason}")
        pytest.skip(reason)
    return found


@pytest.fixture(scope="module")
def browser():
    executable = _chromium()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as driver:
        launched = driver.chromium.launch(executable_path=executable, args=[
            "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
            "--disable-component-update", "--disable-sync"])
        yield launched
        launched.close()


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """OUT/<target>/report.html for the cheap targets, OUT/index.html over them."""
    out = tmp_path_factory.mktemp("site")
    for target in TARGETS:
        main(["reproduce", target, "--out", str(out), "--html"])
    index, board = write_index(out, {target: out / target for target in TARGETS})
    return out, index, board


def load(browser, path: Path):
    """The page at ``path`` after load, and what went wrong while loading it."""
    problems = []
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    view = context.new_page()
    view.on("console", lambda message: problems.append(f"console {message.type}: {message.text}")
            if message.type in ("error", "warning") else None)
    view.on("pageerror", lambda error: problems.append(f"page error: {error}"))
    view.on("requestfailed", lambda request: problems.append(f"request failed: {request.url}"))
    view.goto(path.as_uri(), wait_until="load")
    return view, problems


def images(view) -> list[dict]:
    return view.eval_on_selector_all(
        "img", "all => all.map(i => ({complete: i.complete, width: i.naturalWidth, alt: i.alt}))")


def test_the_harness_sees_a_console_error(browser, tmp_path):
    """A page that tries to load from outside: its content security policy blocks it, and the blocked
    load is a console error here (so a clean page below means a self-contained one)."""
    path = tmp_path / "outside.html"
    path.write_text(page("t", "<img src=\"https://example.invalid/x.png\" alt=\"x\">"))
    view, problems = load(browser, path)
    assert any("Content Security Policy" in p for p in problems), problems
    assert images(view)[0]["width"] == 0
    view.context.close()


@pytest.mark.parametrize("target", TARGETS)
def test_run_page_loads_clean_with_every_image_and_table(browser, site, target):
    out, _, board = site
    view, problems = load(browser, out / target / PAGE)
    assert problems == []
    found = images(view)
    pngs = sorted(p.name for p in (out / target).glob("*.png"))
    assert sorted(i["alt"] for i in found) == pngs
    assert bool(pngs) == (target == "figure-2.1")  # table-3.2 (the bracing) draws no figure
    assert all(i["complete"] and i["width"] > 0 for i in found), found
    assert view.locator("h1").inner_text() == target
    tables = next(t["tables"] for t in board["targets"] if t["target"] == target)
    if target == "table-3.2":
        assert tables == ["3.2"]
        table = view.locator("table.reproduced[data-table='3.2']")
        labels = table.locator("tbody tr:not(.section) th").all_inner_texts()
        assert [label.splitlines()[0] for label in labels] == json_labels(out / target / "table-3.2.json")
        assert labels[0].startswith("Uncontrolled")
        statuses = table.locator("td[data-status]").evaluate_all("all => all.map(c => c.dataset.status)")
        assert len(statuses) == len(labels) * 7 and statuses[:6] == ["within"] * 6  # uncontrolled: fitted
        assert "within" in view.locator("div.counts").inner_text()
    else:
        assert view.locator("table.reproduced").count() == 0 and not tables
    assert view.locator("#provenance + table tr").count() > 3
    view.context.close()


def json_labels(path: Path) -> list[str]:
    return [row["label"] for row in json.loads(path.read_text())["rows"]]


def test_index_page_loads_clean_lists_every_seed_number_and_keeps_a_screenshot(browser, site):
    out, index, board = site
    view, problems = load(browser, index)
    assert problems == []
    assert all(i["complete"] and i["width"] > 0 for i in images(view))
    rows = view.locator("table.fidelity tr[data-status]")
    assert rows.count() == len(board["cells"]) and board["counts"]["seed numbers"] > 0
    seed_number_rows = view.locator("table.fidelity tr[data-status]:not([data-status='seed dash'])").count()
    assert seed_number_rows == board["counts"]["seed numbers"]
    boxes = dict(zip(view.locator("div.counts div").evaluate_all("all => all.map(b => b.dataset.count)"),
                     map(int, view.locator("div.counts div b").all_inner_texts())))
    assert boxes["seed numbers"] == board["counts"]["seed numbers"]
    assert boxes["within tolerance"] == board["counts"]["within"]
    targets = view.locator("table.targets tbody tr td:first-child a")
    assert targets.all_inner_texts() == list(TARGETS)
    for href in targets.evaluate_all("all => all.map(a => a.getAttribute('href'))"):
        assert (out / href).is_file(), href
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    shot = ARTIFACTS / "index.png"
    view.screenshot(path=str(shot), full_page=True)
    assert shot.stat().st_size > 10_000
    print(f"screenshot of the index page: {shot}")
    view.context.close()
