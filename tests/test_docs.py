"""Every TOML snippet and shell command in README.md and docs/*.md is executed, so the
documentation cannot drift from the code.

* ```` ```toml ```` blocks are validated exactly as ``seamanip check`` validates a file (the
  CLI's own ``check`` in-process), in a scratch directory holding a copy of ``scenarios/``
  so that ``extends = "oscillator.toml"`` resolves. An HTML comment on the line before the
  fence says what a snippet is when it is not a whole scenario:
  ``<!-- docs-test: fragment of FILE -->`` (keys merged over the ready-made scenario FILE,
  as ``extends`` does) or ``<!-- docs-test: urdf-added-mass EXAMPLE -->`` (an added-mass
  table for :func:`seamanip.multibody.urdf.load_urdf` of the bundled URDF EXAMPLE).
* ```` ```bash ```` blocks are run line by line, in order, in one scratch directory per
  block (so ``init`` then ``check`` of the written file works). Cheap commands run for
  real (``check``, ``init``, ``info``, ``--help``, ``run`` of the reference ``oscillator``
  kind). Expensive ones are at least checked: ``run``/``sweep``/``view``'s scenario files
  pass ``check``, their arguments parse, and a results directory they read was written by
  an earlier line; ``pip install`` names extras that exist; the test suite and the demo
  exist. ``convert`` runs on a database shipped in the repository; on the user's own files
  (absent here) its arguments are parsed.

Budget: the whole module stays under 60 s (scenario checks only import the kinds).
"""

from __future__ import annotations

import re
import shlex
import shutil
import tomllib
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
_DIRECTIVE = re.compile(r"<!--\s*docs-test:\s*(.*?)\s*-->")


@dataclass
class Block:
    path: Path
    line: int
    lang: str
    text: str
    directive: str

    @property
    def where(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


def _blocks(lang: str) -> list[Block]:
    out = []
    for p in DOCS:
        lines = p.read_text(encoding="utf-8").splitlines()
        i = 0
        while i < len(lines):
            m = re.match(r"^```(\w*)\s*$", lines[i])
            if m:
                start, j = i, i + 1
                while j < len(lines) and not lines[j].startswith("```"):
                    j += 1
                prev = next((lines[k] for k in range(start - 1, -1, -1) if lines[k].strip()),
                            "")
                d = _DIRECTIVE.search(prev)
                if m.group(1) == lang:
                    out.append(Block(p, start + 1, lang, "\n".join(lines[start + 1:j]),
                                     d.group(1) if d else ""))
                i = j + 1
            else:
                i += 1
    return out


TOML_BLOCKS = _blocks("toml")
BASH_BLOCKS = _blocks("bash")


def _scratch(tmp_path: Path) -> Path:
    work = tmp_path / "work"
    shutil.copytree(ROOT / "scenarios", work / "scenarios")
    for f in (ROOT / "scenarios").glob("*.toml"):  # snippets extend them by bare name
        shutil.copy(f, work / f.name)
    return work


def _cli(argv: list[str], capsys) -> tuple[int, str, str]:
    from seamanip.cli import main

    rc = main(argv)
    c = capsys.readouterr()
    return rc, c.out, c.err


def test_docs_have_snippets():
    # the extraction itself works (a parser bug must not make the test vacuous)
    assert len(TOML_BLOCKS) >= 6 and len(BASH_BLOCKS) >= 5
    unlabelled_commands = []
    for p in DOCS:
        text = p.read_text(encoding="utf-8")
        for m in re.finditer(r"^```\n(.*?)^```", text, flags=re.S | re.M):
            if re.search(r"^\s*(seamanip|python3? -m seamanip) ", m.group(1), flags=re.M):
                unlabelled_commands.append(p.name)
    assert not unlabelled_commands, f"command blocks without ```bash: {unlabelled_commands}"


@pytest.mark.parametrize("block", TOML_BLOCKS, ids=[b.where for b in TOML_BLOCKS])
def test_toml_snippet_is_valid(block, tmp_path, monkeypatch, capsys):
    work = _scratch(tmp_path)
    monkeypatch.chdir(work)
    tomllib.loads(block.text)  # TOML syntax first, with the snippet's own line numbers
    f = work / "snippet.toml"
    if block.directive.startswith("urdf-added-mass"):
        from seamanip.multibody.urdf import example_path, load_urdf

        f.write_text(block.text, encoding="utf-8")
        arm = load_urdf(example_path(block.directive.split()[1]), added_mass=str(f),
                        rho=1025.0)
        assert arm.chain.n > 0
        return
    if block.directive.startswith("fragment of "):
        base = block.directive.removeprefix("fragment of ").strip()
        assert (work / base).is_file(), f"{block.where}: no base scenario {base}"
        f.write_text(f'extends = "{base}"\n' + block.text + "\n", encoding="utf-8")
    else:
        assert not block.directive, f"{block.where}: unknown directive {block.directive!r}"
        f.write_text(block.text + "\n", encoding="utf-8")
    rc, out, err = _cli(["check", str(f)], capsys)
    assert rc == 0, f"{block.where}: seamanip check says: {err.strip()}"


# --- shell commands ---------------------------------------------------------------------

#: kinds cheap enough to run in full here (the reference kind: < 1 s)
_CHEAP_KINDS = {"oscillator"}


def _commands(text: str) -> list[list[str]]:
    cmds = []
    for raw in text.splitlines():
        line = raw.split(" #", 1)[0].strip()
        if not line or line.startswith("#"):
            continue
        for part in line.split("&&"):
            cmds.append(shlex.split(part.strip()))
    return cmds


def _kind(path: Path) -> str:
    from seamanip.scenarios.load import load_scenario

    return load_scenario(path).kind


def _run_command(argv: list[str], work: Path, made: set[Path], where: str, capsys) -> None:
    from seamanip.cli import build_parser

    if argv[:3] in (["python3", "-m", "pip"], ["python", "-m", "pip"]):
        assert argv[3] == "install", where
        extras = set()
        for a in argv[4:]:
            m = re.fullmatch(r"\.\[([\w,]+)\]", a)
            if m:
                extras |= set(m.group(1).split(","))
        declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
            "optional-dependencies"]
        assert extras <= set(declared), f"{where}: unknown extras {extras - set(declared)}"
        return
    if argv[:3] in (["python3", "-m", "pytest"], ["python", "-m", "pytest"]):
        assert (ROOT / "tests").is_dir(), where  # the suite itself: not run from here
        return
    if argv[:3] in (["python3", "-m", "seamanip"], ["python", "-m", "seamanip"]):
        argv = ["seamanip", *argv[3:]]
    assert argv[0] == "seamanip", f"{where}: no rule for the command {shlex.join(argv)!r}"
    args = argv[1:]
    sub = args[0] if args else ""
    parsed = build_parser().parse_args(args)  # exits on a bad option: fails the test
    if sub in ("check", "init", "info") or "--help" in args:
        rc, out, err = _cli(args, capsys)
        assert rc == 0, f"{where}: {shlex.join(argv)} -> {err.strip()}"
        if sub == "init":
            made.add((work / parsed.out).resolve())
        return
    if sub == "demo":  # half a minute: its own test runs it (tests/systems)
        rc, _, err = _cli(["demo", "--help"], capsys)
        assert rc == 0, where
        return
    if sub in ("run", "sweep"):
        f = work / parsed.file
        assert f.is_file() or f.resolve() in made, f"{where}: {parsed.file} does not exist"
        rc, _, err = _cli(["check", str(f)], capsys)
        assert rc == 0, f"{where}: {parsed.file}: {err.strip()}"
        if sub == "sweep":
            from seamanip.scenarios.load import load_scenario

            assert load_scenario(f).sweep is not None, f"{where}: {parsed.file} has no [sweep]"
        out = work / (parsed.out or "results")
        if sub == "run" and _kind(f) in _CHEAP_KINDS:
            rc, _, err = _cli(args, capsys)
            assert rc == 0, f"{where}: {shlex.join(argv)} -> {err.strip()}"
            assert (out / "results.nc").is_file(), where
        made.add(out.resolve())
        return
    if sub in ("plot", "view"):
        d = (work / parsed.dir).resolve()
        assert d in made, f"{where}: {parsed.dir} is not written by an earlier command"
        if (d / "results.nc").is_file():  # written for real above: redraw it
            rc, _, err = _cli(args, capsys)
            assert rc == 0, f"{where}: {shlex.join(argv)} -> {err.strip()}"
        return
    if sub == "convert":  # a shipped database is converted; the user's own files: parsed
        if (work / parsed.input).is_file() or (ROOT / parsed.input).is_file():
            src = work / parsed.input if (work / parsed.input).is_file() else ROOT / parsed.input
            rc, _, err = _cli(["convert", str(src), *args[2:]], capsys)
            assert rc == 0, f"{where}: {shlex.join(argv)} -> {err.strip()}"
            assert (work / args[2]).is_file(), where
        return
    raise AssertionError(f"{where}: no rule for the command {shlex.join(argv)!r}")


@pytest.mark.parametrize("block", BASH_BLOCKS, ids=[b.where for b in BASH_BLOCKS])
def test_shell_commands_run_or_check(block, tmp_path, monkeypatch, capsys):
    work = _scratch(tmp_path)
    monkeypatch.chdir(work)
    made: set[Path] = set()
    cmds = _commands(block.text)
    assert cmds, block.where
    for k, argv in enumerate(cmds):
        _run_command(argv, work, made, f"{block.where} command {k + 1}", capsys)


def test_user_guide_sample_error_lists_the_current_kinds():
    from seamanip.scenarios.registry import KINDS

    text = (ROOT / "docs" / "user_guide.md").read_text(encoding="utf-8")
    m = re.search(r"kind: unknown kind .*?allowed: one of ([\w, ]+)", text)
    assert m, "the user guide's sample 'unknown kind' error is missing"
    assert [k.strip() for k in m.group(1).split(",")] == sorted(KINDS)
