"""Page weight and time to typeset of the built site, page by page, in Debian's Chromium.

Usage::

    python benchmarks/bench_site.py [--site _build/html] [--repeat 3]

Serves the built site (``make site`` first) on 127.0.0.1 and loads every
page of ``_toc.yml`` in a fresh browser context (empty cache), ``repeat``
times.  For each page it prints the bytes the browser fetched, as served and
as they would travel gzip-compressed (how a static host sends them), the
share of plotly.js, and the median times from navigation start to the load
event, to MathJax's first typeset finishing, and to every demo drawn.  The
last lines give the heaviest page and its ratios to the lightest page.
"""

import argparse
import gzip
import statistics
import sys
from pathlib import Path

from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from tests.site.visit import launch_chromium, serve, site_pages

# Runs before the page's scripts: note when MathJax's first typeset and the demos finish.
TIMING_HOOK = """
(() => {
  const timer = setInterval(() => {
    const promise = window.MathJax && window.MathJax.startup && window.MathJax.startup.promise;
    if (promise) {
      clearInterval(timer);
      promise.then(() => { window.__typesetDone = performance.now(); });
    }
  }, 2);
  const demos = setInterval(() => {
    const figures = [...document.querySelectorAll("figure.rot-demo")];
    if (document.readyState !== "loading" && figures.every((f) => f.dataset.renders)) {
      clearInterval(demos);
      window.__demosDone = performance.now();
    }
  }, 5);
})();
"""

READ_TIMES = """() => ({
  load: performance.getEntriesByType("navigation")[0].loadEventEnd,
  typeset: window.__typesetDone ?? null,
  demos: document.querySelector("figure.rot-demo") ? window.__demosDone ?? null : null,
})"""


def measure(browser, url):
    """One cold load of ``url``: bytes per response and the page's timings."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    context.add_init_script(TIMING_HOOK)
    page = context.new_page()
    bodies = []
    page.on("requestfinished", lambda request: bodies.append((request.url, request.response())))
    page.goto(url, wait_until="load")
    page.wait_for_function("() => (!window.MathJax || window.__typesetDone) && "
                           "(!document.querySelector('figure.rot-demo') || window.__demosDone)",
                           timeout=120_000)
    times = page.evaluate(READ_TIMES)
    sizes = []
    for address, response in bodies:
        body = response.body() if response else b""
        sizes.append((address, len(body), len(gzip.compress(body, compresslevel=6))))
    context.close()
    return sizes, times


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--site", type=Path, default=ROOT / "_build" / "html")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    if not (args.site / "index.html").is_file():
        sys.exit(f"error: no built site at {args.site}: run `make site` first")
    rows = []
    with serve(args.site) as base, sync_playwright() as playwright:
        browser = launch_chromium(playwright)
        for path in site_pages():
            runs = [measure(browser, base + path) for _ in range(args.repeat)]
            sizes = runs[0][0]
            plotly = sum(raw for address, raw, _ in sizes if "plotly" in address)
            median = {key: statistics.median(run[1][key] for run in runs) if runs[0][1][key] else None
                      for key in ("load", "typeset", "demos")}
            rows.append((path, len(sizes), sum(s[1] for s in sizes), sum(s[2] for s in sizes),
                         plotly, median))
        browser.close()

    def ms(value):
        return f"{value:8.0f}" if value is not None else "       -"

    print(f"{'page':28} {'files':>5} {'served kB':>10} {'gzip kB':>8} {'plotly kB':>9} "
          f"{'load ms':>8} {'typeset':>8} {'demos ms':>8}")
    for path, files, raw, packed, plotly, t in rows:
        print(f"{path:28} {files:5d} {raw / 1e3:10.0f} {packed / 1e3:8.0f} {plotly / 1e3:9.0f} "
              f"{ms(t['load'])} {ms(t['typeset'])} {ms(t['demos'])}")
    heaviest = max(rows, key=lambda row: row[2])
    lightest = min(rows, key=lambda row: row[2])
    print(f"\nheaviest page: {heaviest[0]}: {heaviest[2] / 1e6:.2f} MB served, "
          f"{heaviest[3] / 1e6:.2f} MB gzip, typeset after {heaviest[5]['typeset'] or 0:.0f} ms, "
          f"demos drawn after {heaviest[5]['demos'] or 0:.0f} ms (median of {args.repeat}, "
          f"{sys.platform}, headless Chromium, software WebGL)")
    print(f"ratio heaviest / lightest ({lightest[0]}): weight {heaviest[2] / lightest[2]:.1f}x, "
          f"load time {heaviest[5]['load'] / lightest[5]['load']:.1f}x")


if __name__ == "__main__":
    main()
