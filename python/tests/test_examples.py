"""Examples are tests: python/examples runs, shortened, in the suite."""

import os
import subprocess
import sys


def test_drag_and_plot_writes_a_png(tmp_path, repo):
    output = tmp_path / "energy.png"
    result = subprocess.run(
        [sys.executable, str(repo / "python" / "examples" / "drag_and_plot.py"), "--steps", "8",
         "--output", str(output)],
        capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"}, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "energy plot written to" in result.stdout
    assert output.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and output.stat().st_size > 10_000
