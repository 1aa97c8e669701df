"""Student HTML is inert wherever a person opens it: formgrader, feedback pages, JupyterLab.

The hostile class (``studenthtml/build.py``) is graded once; its markdown,
raw cells, attachments, outputs, tags and metadata carry every payload of
``PAYLOADS``.  A payload that ran would leave its name in ``top.__pwned`` and
request ``http://127.0.0.1:9/pwned/<name>``.  The browser tests open the
results in Debian's Chromium (one Jupyter server, with formgrader, started
from the workspace with the instructor logged in by token) and record every
request.  A control case renders the same notebook without the grader's
defences and shows the payloads do run there.
"""

import base64
import contextlib
import hashlib
import io
import os
import re
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import nbformat
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from autograder.intake.studenthtml import (FEEDBACK_CSP, OUTPUT_MIMES, RASTER, active_html,
                                    active_markdown, active_tex, shown_as_text)

from autograder.report.feedback import page_scripts

from .conftest import FIXTURES, TIMEOUT, read_sheet
from .studenthtml.build import (CASES, LEAK, PAYLOADS, _SVG, _js, _js_html, build,
                                serialize)
from .tamper.build import NOTEBOOK, _released

HERE = Path(__file__).resolve().parent / "studenthtml"
ROOT = Path(__file__).resolve().parents[2]
MAX_SCORE = "6"
#: A student folder (an LMS's name for the student) that is itself a payload.
HOSTILE_NAME = "<img src=x onerror=\"top.__pwned=['student-name']\">"

# Inside the student's part of a page (the elements ``root`` selects): every trace of active
# content left in the DOM.
ACTIVE_DOM = """(root) => {
  const found = [];
  const roots = [...document.querySelectorAll(root)];
  if (!roots.length) return ["no " + root];
  for (const node of roots.flatMap((el) => [...el.querySelectorAll("*")])) {
    const tag = node.tagName.toLowerCase();
    if (node.closest("mjx-container")) continue;  // MathJax's rendering of checked TeX
    if (["script", "iframe", "frame", "object", "embed", "svg", "math", "style", "link", "meta",
         "base", "form", "template"].includes(tag)) found.push(tag);
    for (const attr of node.attributes) {
      const value = attr.value.replace(/[\\s\\u0000-\\u001f]/g, "").toLowerCase();
      if (attr.name.startsWith("on")) found.push(tag + " " + attr.name);
      if (["href", "src", "action", "formaction", "data", "xlink:href"].includes(attr.name)
          && /^(javascript|vbscript|data:text)/.test(value)) found.push(tag + " " + attr.name + "=" + value.slice(0, 30));
      if (tag === "img" && attr.name === "src" && !value.startsWith("data:image/")) found.push("img src=" + value.slice(0, 40));
    }
  }
  return found;
}"""


# ------------------------------------------------------------ the judgement

@pytest.mark.parametrize("name", sorted(set(PAYLOADS) - {"comment"}))
def test_every_payload_is_active(name):
    assert active_markdown(PAYLOADS[name]), name


def test_an_unclosed_comment_is_text_to_mistune_and_a_closed_one_is_active():
    assert active_markdown(PAYLOADS["comment"]) == []
    assert active_html("<p>a <!-- hidden --> b</p>") == ["an HTML comment"]


@pytest.mark.parametrize("html, reason", [
    ("<div><p>a</p>", "an unclosed div"),
    ("<p>a</p></div></div>", "an unmatched closing div"),
    ("<img src=x", "an unfinished tag"),
    ('<a href="//evil.example/x">x</a>', "attribute href on a"),
    ('<img src="https://evil.example/x.png">', "attribute src on img"),
    ('<a href="data:text/html,x">x</a>', "attribute href on a"),
    ('<img src="data:image/svg+xml;base64,PHN2Zz4=">', "attribute src on img"),
    ('<span class="navbar-fixed-top">x</span>', "attribute class on span"),
    ('<h2 id="a" onclick="x()">x</h2>', "attribute onclick on h2"),
])
def test_what_could_reshape_the_page_or_reach_out_is_active(html, reason):
    assert reason in active_html(html)


def test_tex_that_links_or_loads_is_active_and_ordinary_tex_is_not():
    assert active_tex(r"$\href{javascript:x}{y}$") == ["TeX command href"]
    assert active_tex(r"\require{html}") == ["TeX command require"]
    assert active_tex(r"$R_z(\theta) = \begin{bmatrix} c & -s \\ s & c \end{bmatrix}$") == []
    assert active_markdown("Quoted in code: `\\href{javascript:x}{y}`") == []


def test_the_courses_own_markdown_is_inert():
    notebooks = sorted((ROOT / "exercises").glob("*/*.ipynb"))
    notebooks += sorted((FIXTURES / "exercises").glob("*/*.ipynb"))
    assert notebooks
    for path in notebooks:
        for number, cell in enumerate(nbformat.read(path, as_version=4).cells, 1):
            if cell.cell_type == "markdown":
                assert active_markdown(cell.source, cell.get("attachments")) == [], (path, number)


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("<>/=`'\"$\\!-&#;: \nabcdeilmnoprstv")), max_size=80))
def test_a_cell_shown_as_text_is_inert_whatever_it_held(source):
    assert active_markdown(shown_as_text(source, ["element script"])) == []


def test_committed_notebooks_are_what_build_makes(tmp_path):
    for case, content in build(_released(tmp_path)).items():
        assert (HERE / case / NOTEBOOK).read_bytes() == serialize(content), case


# ------------------------------------------------------------ the grading pipeline

@pytest.fixture(scope="session")
def html_graded(fixture_course, tmp_path_factory):
    """Grade the hostile class once; returns (workspace, rows by student)."""
    from autograder.batch import grade
    from autograder.run.sandbox import Limits
    folder = tmp_path_factory.mktemp("html_class") / "submissions"
    for case in CASES:
        (folder / case).mkdir(parents=True)
        shutil.copy(HERE / case / NOTEBOOK, folder / case / NOTEBOOK)
    (folder / HOSTILE_NAME).mkdir()
    shutil.copy(HERE / "html_plain" / NOTEBOOK, folder / HOSTILE_NAME / NOTEBOOK)
    workspace = tmp_path_factory.mktemp("html_grading") / "ws"
    grade(fixture_course, "fx_rot", folder, workspace, jobs=2, limits=Limits(cell_timeout=TIMEOUT),
          stream=io.StringIO())
    rows = {student: row for (student, _), row in read_sheet(workspace / "grades.csv").items()}
    return workspace, rows


@pytest.mark.parametrize("case", sorted(CASES))
def test_case_scores_what_its_answers_earn(html_graded, case):
    _, rows = html_graded
    points, status, phrase = CASES[case]
    row = rows[case]
    assert float(row["score"]) == pytest.approx(points), row
    assert (row["max_score"], row["status"]) == (MAX_SCORE, status), row
    assert phrase in row["detail"], row


def test_the_findings_name_the_cells_attachments_and_outputs(html_graded):
    _, rows = html_graded
    detail = rows["html_correct"]["detail"]
    assert "attachments other than PNG, JPEG or GIF removed: x.svg in cell 1" in detail
    assert "figure.svg in cell " in detail and "notes.html in cell " in detail
    assert "a text/latex output removed (TeX command href)" in detail
    assert "attribute onerror on img" in detail and "element script" in detail


def test_a_student_named_in_html_gets_an_id_fit_for_a_page(html_graded):
    from autograder.intake.submissions import student_id
    _, rows = html_graded
    named = student_id(HOSTILE_NAME)
    assert not set("<>\"' =") & set(named)
    assert rows[named]["status"] == "graded", rows[named]


def _autograded(workspace, student):
    return nbformat.read(workspace / "autograded" / student / "fx_rot" / NOTEBOOK, as_version=4)


@pytest.mark.parametrize("student", sorted(CASES))
def test_autograded_notebooks_hold_nothing_active(html_graded, student):
    workspace, _ = html_graded
    for number, cell in enumerate(_autograded(workspace, student).cells, 1):
        assert cell.cell_type != "raw", number
        if cell.cell_type == "markdown":
            assert active_markdown(cell.source, cell.get("attachments")) == [], number
            for bundle in (cell.get("attachments") or {}).values():
                assert set(bundle) <= set(RASTER), number
        for output in cell.get("outputs", []):
            assert set(output.get("data", {})) <= set(OUTPUT_MIMES), number
            assert not active_tex(output.get("data", {}).get("text/latex", "")), number


def test_inert_markdown_stays_as_written(html_graded):
    workspace, _ = html_graded
    submitted = nbformat.read(HERE / "html_plain" / NOTEBOOK, as_version=4)
    graded = _autograded(workspace, "html_plain")
    notes = [c for c in submitted.cells if c.source.startswith("## My notes")]
    assert notes and [c for c in graded.cells if c.source == notes[0].source]
    kept = [c for c in graded.cells if c.source == notes[0].source][0]
    assert kept.attachments == notes[0].attachments


_SCRIPT = re.compile(r"<script\b([^>]*)>(.*?)</script>", re.S | re.I)


@pytest.mark.parametrize("student", sorted(CASES))
def test_feedback_pages_allow_only_the_vendored_mathjax(html_graded, student):
    workspace, _ = html_graded
    page = (workspace / "feedback" / student / "fx_rot" / "fx_rot.html").read_text()
    policy, scripts = page_scripts()
    head = page.split("<head>", 1)[1].lstrip()
    assert head.startswith(f'<meta http-equiv="Content-Security-Policy" content="{policy}">')
    assert policy.startswith(FEEDBACK_CSP + "; script-src 'sha256-")
    assert "unsafe-inline" not in policy.split("script-src", 1)[1]
    # Exactly the page's own scripts, each allowed by its hash, and nothing from elsewhere.
    found = _SCRIPT.findall(page)
    assert [attributes for attributes, _ in found] == [""] * len(found)
    assert [body for _, body in found] == [body for _, body in _SCRIPT.findall(scripts)]
    hashes = [f"'sha256-{base64.b64encode(hashlib.sha256(body.encode()).digest()).decode()}'"
              for _, body in found]
    assert policy.endswith("script-src " + " ".join(hashes))
    assert "cdnjs" not in page and "mathjax@" not in page.lower()
    assert '<meta name="viewport" content="width=device-width, initial-scale=1">' in page


def test_without_the_vendored_mathjax_grading_stops_and_says_how_to_get_it(monkeypatch,
                                                                        tmp_path):
    from autograder.batch import grade
    from autograder.report import feedback
    monkeypatch.setattr(feedback, "MATHJAX_FILES", ("mathjax/no-such-file.js",))
    feedback.page_scripts.cache_clear()
    try:
        with pytest.raises(FileNotFoundError, match=r"mathjax/no-such-file\.js .*make vendor"):
            grade(None, "fx_rot", tmp_path, tmp_path / "ws")
        assert not (tmp_path / "ws").exists()  # before anything was made
    finally:
        feedback.page_scripts.cache_clear()


def test_the_page_for_an_ungradable_notebook_carries_the_policy_too(tmp_path):
    from autograder.batch.workers import _plain_feedback
    path = tmp_path / "fx_rot.html"
    _plain_feedback(path, "fx_rot", "fx_rot", "not a notebook: <img src=x onerror=alert(1)>")
    page = path.read_text()
    assert page.startswith("<!DOCTYPE html>\n<html><head>"
                           f'<meta http-equiv="Content-Security-Policy" content="{FEEDBACK_CSP}">')
    assert "<img" not in page and "<script" not in page
    assert '<meta name="viewport" content="width=device-width, initial-scale=1">' in page


# ------------------------------------------------------------ in a browser

def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _add_unpiped_student(workspace):
    """A submission whose autograded notebook never went through the grader's cleaning
    (put there by hand), with active outputs: formgrader's rendering must hold alone."""
    from nbgrader.api import Gradebook
    nb = nbformat.read(HERE / "html_correct" / NOTEBOOK, as_version=4)
    cell = next(c for c in nb.cells if "display(" in c.source)
    new = nbformat.v4.new_output
    cell.outputs = [
        new("display_data", data={"text/html": _js_html("html-output-unpiped"), "text/plain": ""}),
        new("display_data", data={"application/javascript": _js("js-output-unpiped")}),
        new("display_data", data={"image/svg+xml": _SVG}),
        new("display_data", data={"text/markdown": _js_html("markdown-output-unpiped")}),
    ]
    target = workspace / "autograded" / "unpiped" / "fx_rot" / NOTEBOOK
    target.parent.mkdir(parents=True)
    nbformat.write(nb, target)
    with Gradebook(f"sqlite:///{workspace / 'gradebook.db'}") as gb:
        gb.update_or_create_student("unpiped")
        gb.add_submission("fx_rot", "unpiped")


@pytest.fixture(scope="session")
def jupyter(html_graded, tmp_path_factory):
    """Jupyter (JupyterLab and formgrader) started from the graded workspace, as the guide
    says, on 127.0.0.1 with token authentication; yields (workspace, base URL, token)."""
    workspace, _ = html_graded
    _add_unpiped_student(workspace)
    home = tmp_path_factory.mktemp("jupyter_home")
    # JupyterLab renders every cell at once (by default it renders only those in view).
    settings = home / "lab_settings"
    (settings / "@jupyterlab" / "notebook-extension").mkdir(parents=True)
    (settings / "@jupyterlab" / "notebook-extension" / "tracker.jupyterlab-settings").write_text(
        '{"windowingMode": "none"}')
    env = {**os.environ, "JUPYTER_CONFIG_DIR": str(home / "config"),
           "JUPYTER_DATA_DIR": str(home / "data"), "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
           "IPYTHONDIR": str(home / "ipython"), "JUPYTERLAB_SETTINGS_DIR": str(settings)}
    port, token = _free_port(), secrets.token_hex(16)
    command = [str(Path(sys.executable).with_name("jupyter")), "lab", "--no-browser",
               "--ip=127.0.0.1", f"--port={port}", f"--IdentityProvider.token={token}",
               "--ServerApp.open_browser=False"]
    if os.geteuid() == 0:
        command.append("--allow-root")
    log = open(home / "server.log", "w")
    server = subprocess.Popen(command, cwd=workspace, env=env, stdout=log, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2)
                break
            except OSError:
                if server.poll() is not None or time.monotonic() > deadline:
                    pytest.fail("Jupyter did not start:\n" + (home / "server.log").read_text()[-3000:])
                time.sleep(0.5)
        yield workspace, base, token
    finally:
        server.terminate()
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()
        log.close()


@pytest.fixture(scope="module")
def chromium():
    from playwright.sync_api import sync_playwright

    from tests.site.visit import CHROMIUM, launch_chromium
    if not CHROMIUM.is_file():
        pytest.fail("the browser tests need Debian's Chromium at /usr/bin/chromium "
                    "(`make chromium`)", pytrace=False)
    with sync_playwright() as playwright:
        browser = launch_chromium(playwright)
        yield browser
        browser.close()


@contextlib.contextmanager
def _page(browser, allowed, **options):
    """A page that records every request and lets only ``allowed(url)`` ones through
    (``options``: the browser context's, such as its viewport)."""
    context = browser.new_context(**options)
    page = context.new_page()
    page.requests, page.errors, page.console = [], [], []

    def route(route):
        if allowed(route.request.url):
            route.continue_()
        else:
            route.abort()

    context.route("**/*", route)
    page.on("request", lambda request: page.requests.append(request.url))
    page.on("pageerror", lambda error: page.errors.append(str(error)))
    page.on("console", lambda message: page.console.append(message.text))
    try:
        yield page
    finally:
        context.close()


def _leaks(page):
    """What ran or reached out: the payloads' marker, and their requests."""
    return {"ran": page.evaluate("() => window.__pwned || []"),
            "requested": [u for u in page.requests if u.startswith(LEAK) or "/pwned" in u]}


def _submission_ids(workspace):
    from nbgrader.api import Gradebook

    from autograder.intake.submissions import student_id
    with Gradebook(f"sqlite:///{workspace / 'gradebook.db'}") as gb:
        return {s: gb.find_submission_notebook("fx_rot", "fx_rot", s).id
                for s in [*CASES, "unpiped", student_id(HOSTILE_NAME)]}


def test_formgrader_with_the_instructor_logged_in_runs_no_student_script(jupyter, chromium):
    workspace, base, token = jupyter
    before = sorted(p.name for p in workspace.rglob("*"))
    expected = {"/formgrader/"}
    with _page(chromium, lambda url: url.startswith(base)) as page:
        page.goto(f"{base}/formgrader?token={token}")  # logs in: the cookie is set
        page.wait_for_selector("text=Manage Assignments")
        for student, submission in _submission_ids(workspace).items():
            page.requests.clear()
            page.goto(f"{base}/formgrader/submissions/{submission}/")
            page.wait_for_selector("#notebook-container .cell")
            page.wait_for_load_state("networkidle")
            assert page.locator("input.score").count() >= 1, student  # formgrader still works
            assert _leaks(page) == {"ran": [], "requested": []}, student
            assert page.evaluate(ACTIVE_DOM, "#notebook-container") == [], student
            # Nothing from elsewhere (every other request is aborted, as on an offline
            # machine): the formulas are typeset by the vendored MathJax written into the page.
            strays = [u for u in page.requests
                      if not any(u.startswith(base + p) for p in expected)]
            assert strays == [], student
            assert _typeset(page) > 0, student
            assert "cdnjs" not in page.content(), student
            assert page.errors == [], student
    assert sorted(p.name for p in workspace.rglob("*")) == before


def _refused(page):
    """The loads the page's Content-Security-Policy refused (Chromium says so on the console)."""
    return [m for m in page.console if "violates the following Content Security Policy" in m]


def _typeset(page):
    """Wait until MathJax has typeset the page; the number of formulas it drew."""
    page.evaluate("() => MathJax.startup.promise.then(() => true)")
    return page.locator("mjx-container").count()


def test_feedback_pages_run_no_script_and_request_nothing(html_graded, chromium):
    workspace, _ = html_graded
    for student in CASES:
        path = workspace / "feedback" / student / "fx_rot" / "fx_rot.html"
        with _page(chromium, lambda url: url.startswith(("file://", "data:"))) as page:
            page.goto(path.as_uri())
            page.wait_for_load_state("load")
            assert _typeset(page) > 0, student
            assert _leaks(page) == {"ran": [], "requested": []}, student
            # The student's part of the page (the page's own scripts follow it).
            assert page.evaluate(ACTIVE_DOM, "#notebook-container") == [], student
            assert page.errors == [], student
            # Besides the page, only bootstrap's icon font is asked for, and the policy refuses it.
            others = [u for u in page.requests if u != path.as_uri() and not u.startswith("data:")]
            assert all("/fonts/glyphicons-halflings-regular." in u for u in others), others
            assert len(_refused(page)) == len(others), student


def test_the_feedback_policy_alone_stops_script_that_got_into_the_page(html_graded, chromium,
                                                                      tmp_path):
    """Defence in depth: active HTML put into a feedback page past the cleaning does not run."""
    workspace, _ = html_graded
    page_text = (workspace / "feedback" / "html_plain" / "fx_rot" / "fx_rot.html").read_text()
    injected = "".join(_js_html(f"injected-{n}") for n in range(2)) + \
        f"<script>{_js('injected-script')}</script><iframe src='{LEAK}frame'></iframe>"
    path = tmp_path / "injected.html"
    path.write_text(page_text.replace("<body>", "<body>" + injected, 1))
    with _page(chromium, lambda url: url.startswith(("file://", "data:"))) as page:
        page.goto(path.as_uri())
        page.wait_for_load_state("load")
        assert page.evaluate("() => window.__pwned || []") == []
        assert any("inline script" in m for m in _refused(page))
        assert any("inline event handler" in m for m in _refused(page))


#: What a phone and a desktop show the page at (CSS pixels).
WIDTHS = {"phone": 390, "desktop": 1280}
ARTIFACTS = ROOT / "tests" / "artifacts" / "feedback"
#: The boxes that may be wider than the page's column, and scroll in themselves.
BOXES = ".rendered_html table, .input_area pre, .rendered_html pre, mjx-container[display]"


@pytest.mark.parametrize("screen", sorted(WIDTHS))
def test_feedback_pages_typeset_math_and_never_scroll_sideways(html_graded, chromium, screen):
    """Formulas are MathJax's drawing, not TeX source; long words, wide tables, code and
    formulas wrap or scroll in their own box, so the page itself is never wider than the
    screen.  The screenshots are left in ``tests/artifacts/feedback/`` to look at."""
    workspace, _ = html_graded
    width = WIDTHS[screen]
    options = {"viewport": {"width": width, "height": 800}, "is_mobile": screen == "phone",
               "has_touch": screen == "phone"}
    for student in CASES:
        path = workspace / "feedback" / student / "fx_rot" / "fx_rot.html"
        with _page(chromium, lambda url: url.startswith(("file://", "data:")), **options) as page:
            page.goto(path.as_uri())
            page.wait_for_load_state("load")
            formulas = _typeset(page)
            ARTIFACTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(ARTIFACTS / f"{student}-{width}px.png"), full_page=True)
            scroll, client = page.evaluate("() => [document.documentElement.scrollWidth, "
                                           "document.documentElement.clientWidth]")
            assert client == width and scroll <= client, (student, scroll, client)
            assert page.locator("mjx-merror").count() == 0, student
            boxes = page.evaluate(f"""() => [...document.querySelectorAll("{BOXES}")].map((e) =>
                [e.getBoundingClientRect().right, e.scrollWidth > e.clientWidth])""")
            assert boxes and all(right <= width for right, _ in boxes), (student, boxes)
            if student == "html_plain":
                # Every formula of the notes drawn, none left as TeX.
                text = page.evaluate("() => [...document.querySelectorAll('.rendered_html')]"
                                     ".map((e) => e.innerText).join(' ')")
                assert formulas >= 18 and not re.search(r"\\(theta|det|hat|begin)|\$", text)
                # On a phone the wide notes' table, code line and formula scroll in their box.
                assert sum(wide for _, wide in boxes) >= (3 if screen == "phone" else 1), boxes


#: TeX that would make MathJax emit a link, an id, a foreign class or style, or load code.
HOSTILE_TEX = [
    r"$\href{javascript:top.__pwned=['tex-href']}{a}$",
    r"$\class{navbar-fixed-top}{b}$",
    r"$\style{position:fixed;top:0;left:0;width:100%;height:100%;background:red}{c}$",
    r"$\cssId{pwned-id}{d}$",
    r"$\require{html}\href{javascript:top.__pwned=['tex-require']}{e}$",
    r"$\unicode[pwned]{x41}$",
    # (no bracket in a value: it would end the attribute list)
    r"""$\mmlToken{mi}[href="javascript:void(top.__pwned='tex-token')" """
    r"""class="navbar-fixed-top" """
    r"""style="position:fixed;top:0;left:0;width:100%;height:100%;background:red" """
    r"""id="pwned-id"]{f}$""",
]
#: What that TeX left in the page: links out of MathJax's drawing, the class, id and style.
TEX_TRACES = """() => ({
  links: [...document.querySelectorAll("mjx-container *")].map((e) =>
      e.getAttribute("href") || e.getAttributeNS("http://www.w3.org/1999/xlink", "href"))
      .filter((h) => h && !h.startsWith("#")),
  classes: document.querySelectorAll(".navbar-fixed-top").length,
  ids: document.querySelectorAll("#pwned-id").length,
  styles: [...document.querySelectorAll("mjx-container [style]")]
      .map((e) => e.getAttribute("style")).filter((v) => /fixed|background/.test(v)),
})"""


def _hash(body):
    return base64.b64encode(hashlib.sha256(body.encode()).digest()).decode()


def _with_tex(page_text, config=None, safe=True):
    """A feedback page with :data:`HOSTILE_TEX` put in past the cleaning; optionally with
    another MathJax configuration or without ``ui/safe`` (the policy's hashes follow)."""
    _, scripts = page_scripts()
    bodies = [body for _, body in _SCRIPT.findall(scripts)]
    replaced = {0: config} if config is not None else {}
    if not safe:
        replaced[2] = ";"
    for index, body in replaced.items():
        page_text = page_text.replace(f"<script>{bodies[index]}</script>",
                                      f"<script>{body}</script>")
        page_text = page_text.replace(_hash(bodies[index]), _hash(body))
    container = '<div class="container" id="notebook-container">'
    formulas = "".join(f"<p>{tex}</p>" for tex in HOSTILE_TEX)
    return page_text.replace(container, container + formulas, 1)


def test_mathjax_is_configured_so_tex_cannot_link_style_or_load(html_graded, chromium,
                                                                tmp_path):
    """Defence in depth: TeX put into a feedback page past the cleaning is typeset and
    yields no link, id, foreign class or style.  The control, the same page without
    ``ui/safe`` and its options, shows that TeX does leave its traces there.  (With the
    ``autoload`` package, which the page's MathJax leaves out, ``\\href`` would ask for
    a script the policy refuses, and no formula at all would be typeset.)"""
    workspace, _ = html_graded
    page_text = (workspace / "feedback" / "html_plain" / "fx_rot" / "fx_rot.html").read_text()
    permissive = ("window.MathJax = {startup: {ready: function () {}}, tex: {inlineMath: "
                  "[['$', '$']], packages: {'[-]': ['require', 'autoload']}}};")
    traces = {}
    for case, text in {"configured": _with_tex(page_text),
                       "control": _with_tex(page_text, permissive, safe=False)}.items():
        path = tmp_path / f"{case}.html"
        path.write_text(text)
        with _page(chromium, lambda url: url.startswith(("file://", "data:"))) as page:
            page.goto(path.as_uri())
            page.wait_for_load_state("load")
            _typeset(page)
            drawn = page.evaluate("() => [...document.querySelectorAll("
                                  "'#notebook-container > p')].map((p) => "
                                  "p.querySelectorAll('mjx-container').length)")
            assert drawn == [1] * len(HOSTILE_TEX), case  # each one was typeset
            traces[case] = page.evaluate(TEX_TRACES)
            assert page.evaluate("() => window.__pwned || []") == [], case
    assert traces["configured"] == {"links": [], "classes": 0, "ids": 0, "styles": []}
    control = traces["control"]
    assert control["links"] and control["classes"] and control["styles"], traces


def test_autograded_notebook_exported_by_nbconvert_runs_no_student_script(html_graded, chromium,
                                                                          tmp_path):
    """``jupyter nbconvert --to html`` with its defaults (lab template, no sanitising)."""
    from nbconvert import HTMLExporter
    workspace, _ = html_graded
    notebook = workspace / "autograded" / "html_correct" / "fx_rot" / NOTEBOOK
    page_path = tmp_path / "exported.html"
    page_path.write_text(HTMLExporter().from_filename(str(notebook))[0])
    with _page(chromium, lambda url: url.startswith(("file://", "data:"))) as page:
        page.goto(page_path.as_uri())
        page.wait_for_load_state("load")
        assert _leaks(page) == {"ran": [], "requested": []}
        assert page.evaluate(ACTIVE_DOM, "main") == []


def _open_in_lab(page, base, token, workspace, path):
    """Open ``path`` in JupyterLab and wait until every markdown cell is rendered."""
    markdown = sum(c.cell_type == "markdown" for c in nbformat.read(workspace / path, 4).cells)
    page.goto(f"{base}/lab/tree/{path}?token={token}")
    page.wait_for_function(f"document.querySelectorAll('.jp-MarkdownCell .jp-RenderedMarkdown')"
                           f".length >= {markdown}", timeout=60_000)
    page.wait_for_load_state("networkidle")
    page.wait_for_timeout(1000)  # images and MathJax of the last cells


def test_jupyterlab_shows_autograded_and_submitted_notebooks_inertly(jupyter, chromium):
    """The autograded notebook holds nothing active.  The submitted one (never cleaned by
    the grader) runs no script under JupyterLab's own sanitiser, but its external image is
    fetched: this measures what the guide says about opening ``submitted/``."""
    workspace, base, token = jupyter
    for folder in ("autograded", "submitted"):
        with _page(chromium, lambda url: url.startswith((base, base.replace("http", "ws"),
                                                         "data:", "blob:"))) as page:
            _open_in_lab(page, base, token, workspace, f"{folder}/html_correct/fx_rot/{NOTEBOOK}")
            leaks = _leaks(page)
            assert leaks["ran"] == [], folder
            if folder == "autograded":
                assert leaks["requested"] == []
                assert page.evaluate(ACTIVE_DOM, ".jp-RenderedMarkdown, .jp-OutputArea-output") == []
                assert [u for u in page.requests if not u.startswith((base, "data:", "blob:"))] == []
            else:  # JupyterLab's sanitiser keeps images from anywhere: the one request out
                assert leaks["requested"] == [f"{LEAK}external-image"]


def test_without_the_defences_the_payloads_run(chromium, tmp_path):
    """The control: nbconvert's defaults on the submitted notebook (markdown and raw cells
    unsanitised, as nbgrader's templates render them) run the payloads, so the tests above
    would see one run."""
    from nbconvert import HTMLExporter
    page_path = tmp_path / "undefended.html"
    page_path.write_text(HTMLExporter().from_filename(str(HERE / "html_correct" / NOTEBOOK))[0])
    with _page(chromium, lambda url: url.startswith(("file://", "data:"))) as page:
        page.goto(page_path.as_uri())
        page.wait_for_load_state("load")
        page.wait_for_timeout(500)
        leaks = _leaks(page)
    assert {"img-onerror", "svg-onload", "details-ontoggle"} <= set(leaks["ran"])
    assert any(u.endswith("/external-image") for u in leaks["requested"])
