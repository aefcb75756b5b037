"""The README's Python snippet ("Use it as a library") runs as written, from the project root."""
import os
import re

from conftest import ROOT


def test_readme_python_snippet(capsys):
    text = (ROOT / "README.md").read_text()
    section = text.split("## Use it as a library", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "(2, 3)" in out and "->" in out
