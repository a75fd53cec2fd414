"""The front door and the docs: every measured block matches its record, every link
resolves, README stays a guide (about 150 lines), and every measured record is listed
with the command and commit that made it."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
MEASURED = ROOT / "benchmarks/measured"
#: what no record may hold: a machine's absolute paths
MACHINE_PATHS = ("/work/", "/tmp/", "/root/", "/home/")
#: a commit: 7 to 40 hex digits
COMMIT = re.compile(r"\b[0-9a-f]{7,40}\b")


def listed_records(readme: str) -> list[tuple[list[str], str]]:
    """The rows of the records' table in benchmarks/measured/README.md: each row's file
    names (``x.json/.csv/.png`` names x.json, x.csv and x.png) and its command cell."""
    rows = []
    for line in readme.splitlines():
        if not line.startswith("| `"):
            continue
        first, _, command = (c.strip() for c in line.strip().strip("|").split(" | "))
        names = []
        for token in re.findall(r"`([^`]+)`", first):
            base, *suffixes = token.split("/")
            names += [base, *(Path(base).stem + s for s in suffixes)]
        rows.append((names, command))
    return rows


def record_problems(folder: Path) -> list[str]:
    """What is wrong with the records in ``folder``: a file its README's table does not
    list, a row naming no file there, a row without its command or without the commit
    (a hex commit, or the file's `commit` field where it is recorded), a record that
    holds an absolute machine path."""
    problems, named = [], set()
    for names, command in listed_records((folder / "README.md").read_text()):
        named.update(names)
        problems += [f"listed, not there: {n}" for n in names if not (folder / n).is_file()]
        if not command:
            problems.append(f"no command: {names[0]}")
        elif not (COMMIT.search(command) or "`commit`" in command):
            problems.append(f"no commit: {names[0]}")
    for f in sorted(folder.iterdir()):
        if f.name != "README.md" and f.name not in named:
            problems.append(f"not listed: {f.name}")
        if f.suffix in (".json", ".csv", ".md"):
            text = f.read_text()
            problems += [f"{f.name}: holds {p}" for p in MACHINE_PATHS if p in text]
    return problems


def test_every_measured_block_matches_its_record():
    run = subprocess.run([sys.executable, "-m", "benchmarks.doc_numbers", "--check"], cwd=ROOT,
                         capture_output=True, text=True, timeout=60)  # fmt: skip
    assert run.returncode == 0, run.stdout + run.stderr


def test_a_changed_record_makes_its_block_stale(tmp_path, monkeypatch):
    """The check can fail: a record that says another wall time is not what README says."""
    from benchmarks import doc_numbers

    text = (ROOT / "README.md").read_text()
    original = doc_numbers._load

    def edited(name):
        data = original(name)
        if name == f"{doc_numbers.STUDY}_wall.json":
            data = {**data, "wall_s": data["wall_s"] + 60}
        return data

    monkeypatch.setattr(doc_numbers, "_load", edited)
    _, stale = doc_numbers.refreshed(text)
    assert stale == ["study_summary"]


def test_links_and_named_records_exist():
    missing = []
    for doc in DOCS:
        text = doc.read_text()
        for target in re.findall(r"\]\(([^)#\s]+)\)", text):
            if "://" not in target and not (doc.parent / target).exists():
                missing.append(f"{doc.name}: {target}")
        for name in re.findall(r"benchmarks/measured/([\w.-]+\.(?:json|csv|md|png))", text):
            if not (ROOT / "benchmarks/measured" / name).exists():
                missing.append(f"{doc.name}: benchmarks/measured/{name}")
    assert not missing, missing


def test_every_record_is_listed_with_its_command_and_commit():
    assert record_problems(MEASURED) == []


def test_an_unlisted_record_or_a_machine_path_is_found(tmp_path):
    """The check can fail: the listed files and one more, one of them with a path."""
    (tmp_path / "README.md").write_text((MEASURED / "README.md").read_text())
    for names, _ in listed_records((MEASURED / "README.md").read_text()):
        for name in names:
            (tmp_path / name).write_text("{}\n")
    (tmp_path / "orphan.json").write_text("{}\n")
    (tmp_path / "hard_cases.csv").write_text("run\n/home/someone/runs/v15\n")
    assert record_problems(tmp_path) == [
        "hard_cases.csv: holds /home/",
        "not listed: orphan.json",
    ]
    (tmp_path / "README.md").write_text("| file | what | command |\n| `orphan.json` | x |  |\n")
    assert "no command: orphan.json" in record_problems(tmp_path)


def test_readme_is_a_front_door():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= 170, len(lines)
    heads = [ln for ln in lines if ln.startswith("## ")]
    assert heads[0] == "## Two commands (fresh Debian machine, Python 3.10+)"
    assert "    bash .ci/setup && snakemake --cores 2" in lines
    assert "    bash .ci/setup && python3 -m pytest" in lines
    assert max(len(ln) for ln in lines) <= 100


def test_readmes_config_is_the_default_config():
    """Every value of README's config snippet is config/config.yaml's (a study copied from
    it gets the default study's settings, the mesh motion among them)."""
    import yaml

    text = (ROOT / "README.md").read_text()
    snippet = yaml.safe_load(re.search(r"```yaml\n(scene: .*?)```", text, re.S)[1])
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    for key, value in snippet.items():
        if isinstance(value, dict):
            assert value.items() <= config[key].items(), key
        else:
            assert value == config[key], key
    assert snippet["set"] == config["set"]  # every override: none left out


def test_every_measured_marker_is_a_block_the_generator_knows():
    from benchmarks import doc_numbers

    for doc in DOCS:
        text = doc.read_text()
        begins = re.findall(r"<!-- BEGIN measured:([^ ]+) -->", text)
        found = [m.group("name") for m in doc_numbers.BLOCK.finditer(text)]
        assert begins == found, (doc.name, begins, found)
        assert set(found) <= set(doc_numbers.BLOCKS), doc.name
