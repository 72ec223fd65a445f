"""docs/ against the code: citations that resolve, and reference pages that cannot drift.

Every ``docs/<page>.md#<anchor>`` the code, configs, tests, benchmarks, Makefile and README cite (and
every link between the pages) must name a page and a heading that exist; the team's old
citations are gone. The config tables are regenerated from the validation and compared; the log
page's topics, fields, units, phases, events and entities are compared with the code that writes
them; the commands page with the command line's options; the summaries page with the JSON objects
the commands print when run on short settings; the model page's reference objects with the configs
and the model.
"""

from __future__ import annotations

import ast
import io
import json
import re
import tokenize
from pathlib import Path
from typing import Any

import pytest
import typer
from conftest import Printed
from typer.testing import CliRunner

from pushcli.cli import app
from pushcli.config import load_object, reference
from pushcli.log import scene
from pushcli.log.schemas import PUSHCLI_SCHEMAS, TOPICS

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
CONFIGS = ROOT / "configs"
CITING = [*(ROOT / d for d in ("pushcli", "configs", "tests", "bench", "docs")), ROOT / "README.md"]
CITING += [ROOT / "Makefile", ROOT / "pyproject.toml"]
TEXT = (".py", ".md", ".yaml", ".yml", ".toml", ".json", "Makefile")
runner = CliRunner()


def text_files() -> list[Path]:
    files = []
    for place in CITING:
        found = sorted(place.rglob("*")) if place.is_dir() else [place]
        files += [p for p in found if p.is_file() and p.name.endswith(TEXT) and "__pycache__" not in p.parts]
    return files


# --- markdown: GitHub's heading anchors, tables under headings ---------------------------------


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation but - and _ dropped, spaces to -."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def headings(path: Path) -> list[str]:
    """A page's headings in order (outside code blocks)."""
    found, fenced = [], False
    for line in path.read_text().splitlines():
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and (m := re.match(r"#{1,6} (.+)", line)):
            found.append(m.group(1))
    return found


def anchors(path: Path) -> set[str]:
    """The anchors of a page's headings, a repeated one with -1, -2, ... as GitHub numbers them."""
    seen: dict[str, int] = {}
    out = set()
    for heading in headings(path):
        base = slug(heading)
        n = seen.get(base, 0)
        seen[base] = n + 1
        out.add(base if n == 0 else f"{base}-{n}")
    return out


def tables(path: Path) -> dict[str, list[list[str]]]:
    """Heading -> the rows of the tables under it (cells stripped; each table's header and rule
    left out)."""
    found: dict[str, list[list[str]]] = {}
    current, fenced, block = "", False, []
    for line in [*path.read_text().splitlines(), ""]:
        fenced = fenced != line.startswith("```")
        if line.startswith("|") and not fenced:
            block.append([c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]])
            continue
        if block:
            found.setdefault(current, []).extend(block[2:])
            block = []
        if not fenced and (m := re.match(r"#{1,6} (.+)", line)):
            current = m.group(1)
    return found


def code(cell: str) -> str:
    """The first code span of a cell."""
    m = re.search(r"`([^`]+)`", cell)
    return m.group(1) if m else cell


# --- citations ---------------------------------------------------------------------------------

CITATION = re.compile(r"docs/([\w.-]+\.md)(?:#([\w-]+))?")
LINK = re.compile(r"\]\(([\w./-]*\.md)?(?:#([\w-]+))?\)")
OLD = re.compile(r"\b(?:NOTES|DESIGN)(?:\.md)?\s*§|" + "STYLE" + r"\.md|paper/" + "NOTES|DESIGN" + r"\.md")


def test_every_citation_names_a_page_and_a_heading_that_exist() -> None:
    dangling, cited = [], 0
    for path in text_files():
        text = path.read_text(encoding="utf-8")
        found = [(DOCS / page, anchor) for page, anchor in CITATION.findall(text)]
        if path.suffix == ".md":  # links between pages, relative to the page
            found += [(path.parent / page if page else path, anchor) for page, anchor in LINK.findall(text)]
        for page, anchor in found:
            cited += 1
            if not page.is_file() or (anchor and anchor not in anchors(page)):
                dangling.append(f"{path.relative_to(ROOT)}: {page.name}#{anchor}")
    assert not dangling, "citations of a page or heading that does not exist:\n" + "\n".join(dangling)
    assert cited > 100  # the code cites docs/ throughout (there were 123 citations to replace)


def test_the_old_citations_are_gone() -> None:
    left = [
        f"{path.relative_to(ROOT)}:{i}: {line.strip()}"
        for path in text_files()
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if OLD.search(line)
    ]
    assert not left, "citations of files outside the repository:\n" + "\n".join(left)


def test_pushcli_model_cites_the_repository() -> None:
    icetea = CONFIGS / "objects" / "icetea.yaml"
    result = runner.invoke(app, ["model", str(icetea), "--contact", "-0.045", "0.01", "--push", "0.02", "0"])
    assert result.exit_code == 0, result.output
    assert "12 l1 l2 (docs/model.md#eq-2a)" in result.output


def test_every_page_is_in_the_index() -> None:
    index = (DOCS / "README.md").read_text()
    pages = {p.name for p in DOCS.glob("*.md")} - {"README.md"}
    assert pages == {page for page, _ in LINK.findall(index) if page}


# --- config ------------------------------------------------------------------------------------


def test_the_config_tables_are_the_code_s_and_every_key_has_a_meaning() -> None:
    assert reference.problems((DOCS / "config.md").read_text()) == []


UNIT = re.compile(r"(N s/m|N s|N/m|m/s|rad/s|kg|Hz|rad|m|N|s)(?![\w/])")


def field_comments() -> dict[tuple[str, str], str]:
    """(class, field) -> the comment at the end of the field's line in pushcli/config/types.py."""
    source = (ROOT / "pushcli" / "config" / "types.py").read_text()
    comments = {
        tok.start[0]: tok.string.lstrip("# ")
        for tok in tokenize.generate_tokens(io.StringIO(source).readline)
        if tok.type == tokenize.COMMENT
    }
    found = {}
    for node in ast.parse(source).body:
        if isinstance(node, ast.ClassDef):
            for item in node.body:
                named = isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name)
                if named and item.end_lineno in comments:
                    found[node.name, item.target.id] = comments[item.end_lineno]
    return found


def test_the_config_units_are_the_ones_the_code_s_comments_give() -> None:
    written = reference.written((DOCS / "config.md").read_text())
    comments, checked, wrong = field_comments(), 0, []
    for name, model in reference.TABLES.items():
        for row in reference.table_rows(model):
            lead = UNIT.match(comments.get((getattr(row.spec, "__name__", ""), row.field), ""))
            if lead:
                checked += 1
                unit = written[name].get(row.key, ("(not documented)", ""))[0]
                if unit.split(",")[0].strip() != lead.group(1):
                    wrong.append(f"{name}: {row.key}: docs say {unit!r}, types.py says {lead.group(1)!r}")
    assert not wrong, "\n".join(wrong)
    assert checked > 30  # most keys carry a unit in types.py


# --- log ---------------------------------------------------------------------------------------

LOG = DOCS / "log.md"
JSON_TYPES = {"integer": "integer", "number": "number", "string": "string", "list of number": "array"}


def test_the_topic_table_is_the_code_s() -> None:
    rows = tables(LOG)["Topics"]
    assert {code(r[0]): code(r[1]) for r in rows} == TOPICS


@pytest.mark.parametrize("name", sorted(PUSHCLI_SCHEMAS))
def test_each_message_s_fields_types_and_units_are_the_schema_s(name: str) -> None:
    rows = tables(LOG)[name]
    properties = PUSHCLI_SCHEMAS[name]["properties"]
    assert [code(r[0]) for r in rows] == list(properties)
    for field, kind, unit, _ in rows:
        prop = properties[code(field)]
        assert JSON_TYPES[kind] == prop["type"], field
        described = UNIT.match(prop.get("description", ""))
        if described:  # the schema's description begins with the unit
            assert unit.split(",")[0] == described.group(1), field


def constants_assigned(path: Path, attribute: str) -> set[str]:
    """The string constants assigned to ``self.<attribute>`` in a module."""
    return {
        node.value.value
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, ast.Assign)
        and any(isinstance(t, ast.Attribute) and t.attr == attribute for t in node.targets)
        and isinstance(node.value, ast.Constant)
    }


def test_the_phases_are_the_push_program_s() -> None:
    phases = constants_assigned(ROOT / "pushcli" / "robot" / "programs" / "push.py", "phase")
    assert {code(r[0]) for r in tables(LOG)["Phases"]} == phases


def event_texts(path: Path) -> set[str]:
    """The literal parts of every message a module's ``self.event(...)`` calls write (the constants in
    the call, and in what the function assigns to the names the call uses)."""
    found = set()
    for func in ast.walk(ast.parse(path.read_text())):
        if not isinstance(func, ast.FunctionDef):
            continue
        calls = [
            n
            for n in ast.walk(func)
            if isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute) and n.func.attr == "event"
        ]
        names = {n.id for c in calls for n in ast.walk(c) if isinstance(n, ast.Name)}
        parts = [*calls, *(a.value for a in ast.walk(func) if isinstance(a, ast.Assign) and _assigns(a, names))]
        for part in parts:
            strings = [n.value for n in ast.walk(part) if isinstance(n, ast.Constant) and isinstance(n.value, str)]
            found |= {s.strip(" :") for s in strings}
    return {text for text in found if len(text) > 3}


def _assigns(node: ast.Assign, names: set[str]) -> bool:
    return any(isinstance(t, ast.Name) and t.id in names for t in node.targets)


def test_every_event_the_run_writes_is_listed() -> None:
    section = LOG.read_text().split("### /events")[1].split("\n### ")[0]
    texts = event_texts(ROOT / "pushcli" / "runner" / "trial.py")
    assert {"contact", "contact lost", "finger slips", "finger sticks", "stop"} <= texts
    assert not {t for t in texts if t not in section}


def test_the_scene_entities_and_the_metadata_are_the_code_s() -> None:
    entities = set(re.findall(r'_entity\(t, "(\w+)"', (ROOT / "pushcli" / "log" / "scene.py").read_text()))
    assert {code(r[0]) for r in tables(LOG)["/scene"]} == entities
    assert scene.FORCE_ARROW_SCALE == 0.05  # docs/log.md#scene: 5 cm per N
    writer = ast.parse((ROOT / "pushcli" / "log" / "writer.py").read_text())
    meta = next(
        n.value for n in ast.walk(writer) if isinstance(n, ast.Assign) and getattr(n.targets[0], "id", "") == "meta"
    )
    assert isinstance(meta, ast.Dict)
    keys = {k.value for k in meta.keys if isinstance(k, ast.Constant)}
    assert {code(r[0]) for r in tables(LOG)["Metadata and attachments"]} == keys


# --- commands ----------------------------------------------------------------------------------


def commands() -> dict[str, Any]:
    """Command name (``import mcube`` for a subcommand; ``""`` the program) -> its click command
    (typer's own copy of click: its groups have ``commands``, its options ``opts``)."""
    root: Any = typer.main.get_command(app)
    found: dict[str, Any] = {"": root}
    for name, command in root.commands.items():
        if hasattr(command, "commands"):
            found.update({f"{name} {sub}": c for sub, c in command.commands.items()})
        else:
            found[name] = command
    return found


def long_options(command: Any) -> set[str]:
    options = [p for p in command.params if p.param_type_name == "option"]
    return {o for p in options for o in p.opts if o.startswith("--")} - {"--help"}


def test_every_command_and_option_is_documented_and_nothing_else() -> None:
    page = tables(DOCS / "commands.md")
    documented = {h.removeprefix("pushcli "): rows for h, rows in page.items() if h.startswith("pushcli ")}
    documented[""] = page["Global options"]
    found = commands()
    assert set(documented) == set(found)
    for name, rows in documented.items():
        options = {o for r in rows for o in re.findall(r"--[\w-]+", r[0])} - {"--help"}
        assert options == long_options(found[name]), name or "pushcli"


def test_the_exit_codes_are_the_ones_the_command_line_uses() -> None:
    codes = {int(r[0]) for r in tables(DOCS / "commands.md")["Exit codes"]}
    assert codes == {0, 1, 2, 130, 143}
    used = set()
    for path in (ROOT / "pushcli" / "cli").glob("*.py"):
        text = path.read_text()
        used |= {int(c) for c in re.findall(r"typer\.Exit\((\d+)\)", text)}
        used |= {int(c) for c in re.findall(r"fail\([^\n]*, (\d+)\)", text)}
    assert used and used <= codes


# --- the model notes ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["icetea", "coffee", "cereal"])
def test_the_reference_objects_are_the_configs_and_the_model_s(name: str) -> None:
    row = next(r for r in tables(DOCS / "model.md")["Reference objects"] if r[0] == name)
    obj = load_object(CONFIGS / "objects" / f"{name}.yaml")
    model = obj.nominal_model()
    assert [float(v) for v in row[1].split(" x ")] == list(obj.shape.size)  # type: ignore[attr-defined]
    assert float(row[2]) == obj.height
    assert float(row[3].split(" / ")[1]) == obj.mass  # the scale weight
    assert [float(v) for v in row[4].split(" / ")] == [obj.table.static, obj.table.kinetic]
    assert [float(v) for v in row[5].split(" / ")] == [obj.finger.static, obj.finger.kinetic]
    for cell, value in zip(row[6:], (model.f_max(), model.m_max(), model.rho), strict=True):
        digits = len(cell.split(".")[1])  # as printed: half a unit of the last digit
        assert abs(float(cell) - value) <= 0.5 * 10.0**-digits, cell


# --- summaries ---------------------------------------------------------------------------------

SUMMARIES = DOCS / "summaries.md"
RUNS = ("simulate", "predict", "push", "explore", "replay", "sweep", "fit", "import mcube, one file")


@pytest.fixture(scope="module")
def summaries(every_command: Printed) -> dict[str, dict[str, Any]]:
    """Every command's summary, on short settings (tests/conftest.py's ``every_command``); of a
    command of many inputs, its aggregate, and its per-input lines under ``<name>, a file|log``."""
    found: dict[str, dict[str, Any]] = {}
    for name, (lines, _) in every_command.items():
        loaded = [json.loads(line) for line in lines]
        assert loaded and all(isinstance(item, dict) for item in loaded), (name, lines)
        if name == "validate":
            found["validate"], found["validate, aggregate"] = loaded[0], loaded[-1]
        elif name in ("import mcube, several files", "replay, several logs"):
            found[name] = loaded[-1]
            found[f"{name}, {'a file' if name.startswith('import') else 'a log'}"] = {"lines": loaded[:-1]}
        else:
            assert len(loaded) == 1, (name, loaded)
            found[name] = loaded[0]
    return found


Row = tuple[str, str, str]  # key pattern, type, when


def documented(heading: str) -> list[Row]:
    return [(code(r[0]), r[1], r[3]) for r in tables(SUMMARIES)[heading]]


def flatten(value: Any, path: str = "") -> list[tuple[str, Any]]:
    """Every key's path (``a.b``, ``a[].b`` for a list of objects) and value, objects included."""
    found = [(path, value)] if path else []
    if isinstance(value, dict):
        for key, item in value.items():
            found += flatten(item, f"{path}.{key}" if path else key)
    elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        for item in value:
            found += [(p, v) for p, v in flatten(item, f"{path}[]") if p != f"{path}[]"]
    return found


def matches(pattern: str, path: str, anything_below: bool) -> bool:
    want, got = pattern.split("."), path.split(".")
    if anything_below and len(got) > len(want):
        got = got[: len(want)]
    return len(want) == len(got) and all(w in ("*", g) for w, g in zip(want, got, strict=True))


def json_type(value: Any) -> str:
    if isinstance(value, bool):
        return "boolean"
    names = {int: "integer", float: "number", str: "string", type(None): "null", dict: "object", list: "list"}
    return names[type(value)]


def type_allows(kind: str, value: Any) -> bool:
    allowed = {part.split()[0] for part in re.sub(r"\([^)]*\)", "", kind).split(" or ")}
    found = json_type(value)
    return "any" in allowed or found in allowed or (found == "integer" and "number" in allowed)


def check_summary(summary: dict[str, Any], rows: list[Row]) -> list[str]:
    problems = []
    paths = dict(flatten(summary))
    for path, value in paths.items():
        row = next((r for r in rows if matches(r[0], path, r[1] == "any")), None)
        if row is None:
            problems.append(f"{path}: not documented")
        elif not type_allows(row[1], value):
            problems.append(f"{path}: {json_type(value)}, documented as {row[1]}")
    for key, _, when in rows:
        parent = key.rpartition(".")[0]
        required = when.startswith("always") and "*" not in key and "[]" not in key
        if required and (not parent or parent in paths) and key not in paths:
            problems.append(f"{key}: documented as always there, missing")
    return problems


def rows_of(command: str) -> list[Row]:
    rows = documented(command)
    return [*documented("Keys of every run"), *rows] if command in RUNS else rows


@pytest.mark.parametrize(
    "command",
    [
        *RUNS,
        "import mcube, several files",
        "replay, several logs",
        "validate",
        "validate, aggregate",
        "examples",
        "model",
        "info",
        "analyze",
        "recover",
        "plot",
        "report",
    ],
)
def test_every_key_of_the_summary_is_documented_with_its_type(
    summaries: dict[str, dict[str, Any]], command: str
) -> None:
    summary = summaries[command]
    assert check_summary(summary, rows_of(command)) == []
    groups = documented("A group's statistics")
    inner = {
        "sweep": [summary.get("aggregates")],
        "report": [summary.get("overall"), *(g for p in summary.get("parameters", []) for g in p["groups"])],
        "import mcube, several files": summaries["import mcube, several files, a file"]["lines"],
        "replay, several logs": summaries["replay, several logs, a log"]["lines"],
    }
    for item in inner.get(command, []):
        assert isinstance(item, dict)
        if command == "import mcube, several files":
            one = rows_of("import mcube, one file") if "error" not in item else documented("A refused input")
            assert check_summary(item, one) == []
        elif command == "replay, several logs":
            assert check_summary(item, rows_of("replay")) == []
        else:
            assert check_summary(item, [r for r in groups if not (command == "sweep" and r[0] in ("label", "x"))]) == []
