"""The course's editorial rules, checked on the sources and on the built site.

One notation (the convention card, with every elementary matrix displayed),
source numbers that carry their source's prefix, no internal worked-example
numbers (E1-E22) and no talk of OCR on a page or in an assignment, no raw
TeX in the HTML, at least five exercises with folded solutions per chapter,
the course repository linked from the one ``_config.yml`` setting, and a
chapter that runs from its downloaded zip.
"""

import ast
import difflib
import html
import json
import re
import zipfile

import nbformat
import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation

import rotlib as rl

from .pages import CHAPTERS, PAGES, ROOT

ASSIGNMENTS = sorted((ROOT / "exercises").glob("*/*.ipynb"))
REPOSITORY = yaml.safe_load((ROOT / "_config.yml").read_text())["repository"]


def page_source(page):
    return (ROOT / f"{page}.md").read_text(encoding="utf-8")


def prose(markdown):
    """The text of a MyST page without its front matter, code cells and directive options."""
    text = re.sub(r"\A---\n.*?\n---\n", "", markdown, flags=re.DOTALL)
    text = re.sub(r"```\{code-cell\}.*?\n```", "", text, flags=re.DOTALL)
    return re.sub(r"^:[\w-]+:.*$", "", text, flags=re.MULTILINE)


def markdown_cells(path):
    return "\n\n".join(cell.source for cell in nbformat.read(path, as_version=4).cells
                       if cell.cell_type == "markdown")


def visible_text(page_html):
    """What a reader sees as text (and tooltips), without math, code, scripts and styles."""
    text = re.sub(r"<(script|style|pre|code)\b.*?</\1>", " ", page_html, flags=re.DOTALL)
    text = re.sub(r'<(span|div) class="(?:[^"]* )?math[ "][^>]*>.*?</\1>', " ", text, flags=re.DOTALL)
    attributes = " ".join(re.findall(r'\b(?:title|alt|aria-label)="([^"]*)"', text))
    return html.unescape(re.sub(r"<[^>]+>", " ", text) + " " + attributes)


def display_math(built_site, page):
    """The TeX of every math block of a page, whitespace collapsed: as the build typeset it
    (book/_ext/static_math.py records it beside the doctrees; the page holds MathJax's
    drawing)."""
    record = json.loads((built_site.parent / ".doctrees" / "static_math.json").read_text())
    return [re.sub(r"\s+", "", formula["tex"]) for formula in record[page] if formula["display"]]


# --- one notation -----------------------------------------------------------------------------

def matrix_tex(*rows):
    r"""``\begin{bmatrix} ... \end{bmatrix}`` for the rows given, without spaces."""
    return r"\begin{bmatrix}" + r"\\".join("&".join(row) for row in rows) + r"\end{bmatrix}"


C, S, MS = r"\cos\theta", r"\sin\theta", r"-\sin\theta"
ELEMENTARY = {
    r"R_X(\theta)=": matrix_tex(("1", "0", "0"), ("0", C, MS), ("0", S, C)),
    r"R_Y(\theta)=": matrix_tex((C, "0", S), ("0", "1", "0"), (MS, "0", C)),
    r"R_Z(\theta)=": matrix_tex((C, MS, "0"), (S, C, "0"), ("0", "0", "1")),
}


def test_notation_page_displays_every_elementary_rotation(built_site):
    blocks = display_math(built_site, "book/notation")
    for name, matrix in ELEMENTARY.items():
        assert any(name + matrix in block for block in blocks), f"{name} is not displayed"


def test_the_displayed_matrices_are_rotlibs():
    # The TeX above, evaluated, against the functions the chapters call.
    theta = 0.3
    c, s = np.cos(theta), np.sin(theta)
    np.testing.assert_allclose(rl.rot_x(theta), [[1, 0, 0], [0, c, -s], [0, s, c]], atol=1e-15)
    np.testing.assert_allclose(rl.rot_y(theta), [[c, 0, s], [0, 1, 0], [-s, 0, c]], atol=1e-15)
    np.testing.assert_allclose(rl.rot_z(theta), [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-15)


def test_craigs_263_shows_its_three_factors(built_site):
    # Craig (2.63) as the product of its three factors, each displayed under its own name
    # (one per line, so that the display fits a phone's width).
    blocks = display_math(built_site, "book/euler_angles")
    factors = [r"R_Z(\alpha)=" + matrix_tex((r"c\alpha", r"-s\alpha", "0"), (r"s\alpha", r"c\alpha", "0"),
                                           ("0", "0", "1")),
               r"R_Y(\beta)=" + matrix_tex((r"c\beta", "0", r"s\beta"), ("0", "1", "0"),
                                          (r"-s\beta", "0", r"c\beta")),
               r"R_X(\gamma)=" + matrix_tex(("1", "0", "0"), ("0", r"c\gamma", r"-s\gamma"),
                                           ("0", r"s\gamma", r"c\gamma"))]
    product = r"=R_Z(\alpha)\,R_Y(\beta)\,R_X(\gamma)"
    assert any(product in block and all(factor in block for factor in factors) for block in blocks)



# Craig's entry shorthand, c alpha = cos(alpha), s alpha = sin(alpha), v theta = 1 - cos(theta),
# and the axis components k_x, k_y, k_z, as the numbers the TeX entries are evaluated at.
SHORTHAND = re.compile(r"([csv])\\(alpha|beta|gamma|theta)|k_([xyz])")


def displayed_columns(blocks, matrix):
    r"""The matrix a display writes as ``matrix = [r_1 r_2 r_3]`` and then one column per line
    (``r_j = \begin{bmatrix} ... \end{bmatrix}``), as TeX entries, rows by columns; spaces
    are collapsed, as display_math leaves them."""
    block = next(block for block in blocks
                 if matrix + r"=\begin{bmatrix}r_1&r_2&r_3\end{bmatrix}" in block)
    columns = [re.search(rf"r_{j}&?=\\begin{{bmatrix}}(.*?)\\end{{bmatrix}}", block).group(1)
               .split(r"\\") for j in (1, 2, 3)]
    return [[column[i] for column in columns] for i in range(3)]


def evaluate_entry(entry, values):
    """A TeX entry in the shorthand (``c\\alphas\\beta-s\\alpha``) as a number: each symbol
    replaced by its value, products by juxtaposition made explicit."""
    product = SHORTHAND.sub(lambda m: f"({float(values[m.group(0)])!r})", entry).replace(")(", ")*(")
    assert re.fullmatch(r"[-+*() 0-9.e]+", product), f"unexpected TeX in entry {entry!r}"
    return eval(product)  # noqa: S307 -- numbers and operators only (checked above)


def test_craigs_264_and_280_are_displayed_column_by_column_and_are_rotlibs(built_site):
    # The two matrices too wide for a phone's column are displayed one column per line;
    # the entries displayed, evaluated, are rotlib's matrices.
    rng = np.random.default_rng(264)
    alpha, beta, gamma, theta = rng.uniform(-np.pi, np.pi, 4)
    k = rng.normal(size=3)
    k /= np.linalg.norm(k)
    values = {r"c\alpha": np.cos(alpha), r"s\alpha": np.sin(alpha), r"c\beta": np.cos(beta),
              r"s\beta": np.sin(beta), r"c\gamma": np.cos(gamma), r"s\gamma": np.sin(gamma),
              r"c\theta": np.cos(theta), r"s\theta": np.sin(theta),
              r"v\theta": 1 - np.cos(theta), "k_x": k[0], "k_y": k[1], "k_z": k[2]}
    for page, matrix, expected in [
            ("book/euler_angles", r"R_{XYZ}(\gamma,\beta,\alpha)",
             rl.rot_z(alpha) @ rl.rot_y(beta) @ rl.rot_x(gamma)),
            ("book/angle_axis", r"R_{\hatk}(\theta)", rl.axis_angle_to_matrix(k, theta))]:
        entries = displayed_columns(display_math(built_site, page), matrix)
        shown = np.array([[evaluate_entry(entry, values) for entry in row] for row in entries])
        np.testing.assert_allclose(shown, expected, atol=1e-14, err_msg=page)


def test_convention_card_names_every_convention():
    card = page_source("book/notation").split("(notation-card)=", 1)[1].split("\n## ", 2)[1]
    for item in ("frames", "rotation matrix", "active", "passive", "fixed (extrinsic)",
                 "body (intrinsic)", "pre", "post", "angle names", "yaw", "pitch", "roll",
                 "source numbers"):
        assert item in card, f"the convention card does not settle {item!r}"


@pytest.mark.parametrize("page", PAGES)
def test_every_definition_list_term_starts_after_a_blank_line(page):
    """A term written straight under the previous definition is read as more of that
    definition: the convention card once showed 13 of its 16 terms."""
    lines = page_source(page).split("\n")
    glued = [lines[i] for i in range(1, len(lines) - 1)
             if re.match(r": \S", lines[i + 1]) and lines[i].strip() and not lines[i].startswith(":")
             and lines[i - 1].strip() and not lines[i - 1].startswith("```")]
    assert glued == [], f"{page}: these terms need a blank line above them"


def test_translation_table_has_every_row():
    table = page_source("book/notation").split("## The card in other notations", 1)[1]
    for row in ("| Craig", "| Lynch and Park", "| Finite Rotations", "| aerospace, 3-2-1",
                "| scipy", "| Eigen", "| ROS", "| MATLAB"):
        assert row in table, f"no {row!r} row in the translation table"
    assert "C_{bn}" in table and "NED" in table


@pytest.mark.parametrize("intrinsic", [True, False])
def test_translation_table_scipy_row(intrinsic):
    # The card's claim: scipy's from_euler spells conventions as rotlib does.
    rng = np.random.default_rng(7)
    angles = rng.uniform(-np.pi, np.pi, (50, 3))
    for sequence in rl.EULER_SEQUENCES:
        if sequence.isupper() != intrinsic:
            continue
        np.testing.assert_allclose(Rotation.from_euler(sequence, angles).as_matrix(),
                                   rl.euler_to_matrix(angles, sequence), atol=1e-13,
                                   err_msg=sequence)


def test_aerospace_dcm_is_the_transpose():
    # C_bn = [T_x](φ)[T_y](θ)[T_z](ψ) = R_nb^T, with R_nb the Z-Y-X (yaw, pitch, roll) matrix.
    yaw, pitch, roll = 0.7, -0.2, 0.4
    dcm = rl.passive_x(roll) @ rl.passive_y(pitch) @ rl.passive_z(yaw)
    R_nb = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
    np.testing.assert_allclose(dcm, R_nb.T, atol=1e-15)


FRAME_CAPITALS = re.compile(r"[IJK]_A|[ijk]_B|\{\}\^\{A\}_\{B\}|\\\{A\\\}|\\\{B\\\}")


@pytest.mark.parametrize("page", CHAPTERS)
def test_chapters_use_the_cards_frames(page):
    # The FR notes' frames A, B and Craig's {A}, {B} appear only where the card translates them.
    paragraphs = [text for text in prose(page_source(page)).split("\n\n")
                  if FRAME_CAPITALS.search(text) and "the card's" not in text
                  and "which he writes" not in text]
    assert not paragraphs, f"{page}: frames outside the card's notation: {paragraphs[:2]}"


# --- source numbers ---------------------------------------------------------------------------

# The numbers the sources use: FR (1.1)-(1.5), Craig (2.63), (2.64), (2.80) and Fig. 2.17,
# MR Defs. and Props. 3.1-3.4 and Figs. 3.7-3.9.
SOURCE_NUMBER = re.compile(r"(?<![\d.])(1\.[1-5]|2\.17|2\.6[34]|2\.80|3\.[1-47-9])(?![\d]|\.\d|e[-+\d])")
PREFIX = re.compile(r"(FR \(|Craig \(|MR (?:Figs?|Props?|Defs?)\. |Craig Fig\. |§|Eigen "
                    r"|\d\)?(?:, \(?| to FR \(|–| and ))$")


def unprefixed(text):
    text = re.sub(r"\s+", " ", text)
    return [text[max(0, m.start() - 25):m.end() + 1] for m in SOURCE_NUMBER.finditer(text)
            if not PREFIX.search(text[:m.start()])]


@pytest.mark.parametrize("page", [p for p in PAGES if p != "book/references"])
def test_source_numbers_carry_their_prefix(page):
    assert not unprefixed(prose(page_source(page))), page


@pytest.mark.parametrize("path", ASSIGNMENTS, ids=lambda p: p.stem)
def test_assignment_markdown_prefixes_source_numbers(path):
    assert not unprefixed(markdown_cells(path)), path.stem


TASK_MODULES = sorted((ROOT / "autograder" / "tasks").glob("ch*.py"))


# What a reader meets through help(): rotlib and the book's helper modules.
LIBRARY_MODULES = sorted([*(ROOT / "rotlib").glob("*.py"), *(ROOT / "book").glob("*.py"),
                          *(ROOT / "book" / "demos").glob("*.py")])


@pytest.mark.parametrize("path", TASK_MODULES + LIBRARY_MODULES,
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_grader_messages_and_docstrings_prefix_source_numbers(path):
    # Case labels, titles and hints reach the student's feedback, and docstrings reach
    # help(), so they follow the same rule.
    strings = [node.value for node in ast.walk(ast.parse(path.read_text()))
               if isinstance(node, ast.Constant) and isinstance(node.value, str)]
    assert not unprefixed("\n".join(strings)), path.stem


def test_the_prefix_check_can_fail():
    assert unprefixed("This is their eq. 1.1, and Figure 3.7 of the book.")
    assert not unprefixed("FR (1.1), Craig (2.64), MR Fig. 3.7, MR Props. 3.1–3.4, §2.8, §3.2.1")


# A chapter's number changes when one is added before it (Part II's numbers did), so a page
# names another chapter by {doc}; "chapter 3 of Lynch and Park" and "its chapter 3" are sources.
OWN_CHAPTER_NUMBER = re.compile(r"(?<!\bits )\b[Cc]hapters? \d+\b(?! of )")


def own_chapter_numbers(text):
    return OWN_CHAPTER_NUMBER.findall(re.sub(r"\s+", " ", text))


@pytest.mark.parametrize("page", PAGES)
def test_chapters_are_named_by_doc_not_by_number(page):
    assert not own_chapter_numbers(prose(page_source(page))), page


def test_the_chapter_number_check_can_fail():
    assert own_chapter_numbers("the unit quaternions of chapter 10, and Chapter 7's turn")
    assert not own_chapter_numbers("chapter 2 of Craig's book, and the notes on its chapter 3")


# A "[" right after \begin{aligned} or \begin{gathered} is read as the environment's optional
# [t]/[b] argument and vanishes from the page: chapter 8's "[x] = ..." lost its "[x]" that way.
SWALLOWED_BRACKET = re.compile(r"\\begin\{(?:aligned|gathered|alignedat|split)\}\s*\[")


@pytest.mark.parametrize("page", PAGES)
def test_no_display_starts_with_a_bracket_tex_would_swallow(page):
    found = SWALLOWED_BRACKET.findall(page_source(page))
    assert not found, (page, found)


def test_the_swallowed_bracket_check_can_fail():
    assert SWALLOWED_BRACKET.search(r"\begin{gathered}[x] = \begin{bmatrix} 0 \end{bmatrix}")
    assert not SWALLOWED_BRACKET.search(r"\begin{gathered}{[x]} = \begin{bmatrix} 0 \end{bmatrix}")


# --- internal numbers, OCR, raw TeX -----------------------------------------------------------

E_NUMBER = re.compile(r"(?<![\w.+-])E\d{1,2}\b")


@pytest.mark.parametrize("page", PAGES)
def test_no_e_number_or_ocr_on_a_page(built_site, page):
    text = visible_text((built_site / f"{page}.html").read_text(encoding="utf-8"))
    assert not E_NUMBER.findall(text), f"{page}: internal worked-example numbers"
    assert "OCR" not in text, f"{page} mentions OCR"


@pytest.mark.parametrize("path", ASSIGNMENTS, ids=lambda p: p.stem)
def test_no_e_number_or_ocr_in_an_assignment(path):
    text = markdown_cells(path)
    assert not E_NUMBER.findall(text) and "OCR" not in text


RAW_TEX = re.compile(r"\\(?:emph|textit|textbf|cite|ref|[a-zA-Z]+\{)|\$\$|\\\(|\\\[")


@pytest.mark.parametrize("page", PAGES)
def test_no_raw_tex_in_the_html(built_site, page):
    # Math is typeset from its own elements; TeX anywhere else is shown to the reader raw.
    found = RAW_TEX.findall(visible_text((built_site / f"{page}.html").read_text(encoding="utf-8")))
    assert not found, f"{page}: raw TeX {found[:5]}"


def test_raw_tex_check_sees_a_tooltip():
    sample = '<a title="notes on Craig, \\emph{Introduction to Robotics}">[2]</a>'
    assert RAW_TEX.findall(visible_text(sample))


# --- exercises --------------------------------------------------------------------------------

@pytest.mark.parametrize("page", CHAPTERS)
def test_at_least_five_exercises_with_folded_solutions(page):
    source = page_source(page)
    exercises = re.findall(r"```\{exercise\}\n:label: (\S+)", source)
    assert len(exercises) >= 5, f"{page}: {len(exercises)} exercises"
    for label in exercises:
        solution = re.search(r"```\{solution(?:-start)?\} " + re.escape(label) + r"\n:class: dropdown",
                             source)
        assert solution, f"{page}: {label} has no folded solution"


@pytest.mark.parametrize("page", CHAPTERS)
def test_exercise_solutions_with_numbers_are_asserted(page):
    # A solution that computes is followed by a hidden cell that asserts what it printed.
    source = page_source(page)
    for block in re.findall(r"```\{solution-start\}.*?```\{solution-end\}", source, flags=re.DOTALL):
        if "```{code-cell}" in block:
            assert ":tags: [remove-cell]" in block, block[:80]


# --- the course repository ----------------------------------------------------------------------

def test_one_repository_setting():
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    assert REPOSITORY["url"].startswith("https://") and config["html"]["use_repository_button"]
    # No page spells the address out: every link goes through {repo}.
    for page in PAGES:
        assert REPOSITORY["url"] not in page_source(page), page


@pytest.mark.parametrize("page", CHAPTERS)
def test_graded_practice_links_its_notebook(built_site, page):
    folder = re.search(r"\{repo\}`exercises/(\w+)/\1\.ipynb`", page_source(page)).group(1)
    target = f'{REPOSITORY["url"]}/blob/{REPOSITORY["branch"]}/exercises/{folder}/{folder}.ipynb'
    page_html = (built_site / f"{page}.html").read_text(encoding="utf-8")
    assert f'href="{target}"' in page_html
    assert f'href="{REPOSITORY["url"]}"' in page_html         # the repository button


def test_graded_practice_paragraphs_are_not_copies():
    paragraphs = []
    for page in CHAPTERS:
        text = page_source(page).split("**Graded practice.**", 1)[1]
        paragraphs.append(re.sub(r"\{repo\}`[^`]*`|Assignment \d", "", text.split("\n\n")[0]))
    for i, first in enumerate(paragraphs):
        for second in paragraphs[i + 1:]:
            assert difflib.SequenceMatcher(None, first, second).ratio() < 0.5, (first, second)


def test_modern_robotics_is_linked(built_site):
    references = (built_site / "book" / "references.html").read_text(encoding="utf-8")
    assert 'href="https://hades.mech.northwestern.edu/index.php/Modern_Robotics"' in references
    assert 'href="https://hades.mech.northwestern.edu/index.php/Modern_Robotics_Videos"' in references


# --- a downloaded chapter runs on its own ----------------------------------------------------

@pytest.mark.parametrize("page", CHAPTERS)
def test_page_zip_holds_what_its_notebook_imports(built_site, page):
    archive_path = built_site / "_sources" / f"{page}.zip"
    assert f'href="../_sources/{page}.zip"' in (built_site / f"{page}.html").read_text(encoding="utf-8")
    name = page.split("/")[-1]
    with zipfile.ZipFile(archive_path) as archive:
        names = set(archive.namelist())
        notebook = nbformat.reads(archive.read(f"{name}/{name}.ipynb").decode(), as_version=4)
    assert {f"{name}/README.txt", f"{name}/rotlib/__init__.py", f"{name}/rotlib/euler.py"} <= names
    code = "\n".join(cell.source for cell in notebook.cells if cell.cell_type == "code")
    # book/'s helpers: modules (figures.py) and packages (demos/, one module per demo).
    for module in set(re.findall(r"^(?:import|from) (\w+)", code, flags=re.MULTILINE)):
        if (ROOT / "book" / f"{module}.py").is_file():
            assert f"{name}/{module}.py" in names, f"{page}.zip lacks {module}.py"
        if (ROOT / "book" / module / "__init__.py").is_file():
            package = {f"{name}/{path.relative_to(ROOT / 'book').as_posix()}"
                       for path in (ROOT / "book" / module).glob("*.py")}
            assert package <= names, f"{page}.zip lacks {sorted(package - names)}"


def test_a_zipped_chapter_runs_from_its_folder(built_site, tmp_path):
    from nbclient import NotebookClient

    with zipfile.ZipFile(built_site / "_sources" / "book" / "so3.zip") as archive:
        archive.extractall(tmp_path)
    folder = tmp_path / "so3"
    notebook = nbformat.read(folder / "so3.ipynb", as_version=4)
    notebook.cells.append(nbformat.v4.new_code_cell(
        "import figures\nprint(rl.__file__)\nprint(figures.__file__)"))
    NotebookClient(notebook, timeout=120, kernel_name="python3",
                   resources={"metadata": {"path": str(folder)}}).execute()
    printed = "".join(output.get("text", "") for output in notebook.cells[-1].outputs)
    # The kernel imported the zip's copies, not the repository's.
    assert printed.split() == [str(folder / "rotlib" / "__init__.py"), str(folder / "figures.py")]
