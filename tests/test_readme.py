"""The README's two set-up commands stay true: CI runs exactly the README's test command."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def commands():
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```bash\n(.+?)\n```", text)


def test_ci_runs_the_readme_test_command():
    install, test = commands()[:2]
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert test in ci, f"{test!r} is not a line of .ci/run"
    # the README's command leaves the slow tests out, and CI runs them after it
    assert '-m "not slow"' in test and ci.index(test) < ci.index(test.replace('-m "not slow"', "-m slow"))
    assert "torch==2.13.0" in install and "pip install -e" in install
    assert any("pip install" in line and "torch==2.13.0" in line for line in ci)
    # CI installs torch before the project, as the README does
    first_torch = next(i for i, line in enumerate(ci) if "torch==2.13.0" in line)
    first_project = next(i for i, line in enumerate(ci) if "-e " in line and "pip install" in line)
    assert first_torch < first_project


def test_readme_python_example_runs(capsys):
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.+?)\n```", text, re.S)
    assert blocks, "the README has no Python example"
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})
    assert "return" in capsys.readouterr().out


def test_ci_lints_with_the_configured_ruff():
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert "python -m ruff check ." in ci
    assert ci.index("python -m ruff check .") < ci.index(commands()[1])
    assert "[tool.ruff" in (ROOT / "pyproject.toml").read_text()
