"""The Python example of docs/embedding.md runs as written."""

import pathlib
import re

DOC = pathlib.Path(__file__).resolve().parents[3] / "docs" / "embedding.md"


def test_the_python_example_of_the_embedding_guide_runs(capsys):
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(), re.S)
    assert blocks, "no python block in docs/embedding.md"
    for block in blocks:
        exec(compile(block, str(DOC), "exec"), {})
    assert "E06" in capsys.readouterr().out  # the ScriptError branch ran
