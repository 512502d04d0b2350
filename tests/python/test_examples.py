"""docs/examples/ run as a user runs them, on a real study."""

import os
import subprocess
import sys

from conftest import SOURCE


def test_the_wave_vs_ripple_example_draws_its_figure(study_folder, tmp_path):
    out = tmp_path / "wave_vs_ripple.png"
    done = subprocess.run(
        [sys.executable, str(SOURCE / "docs/examples/wave_vs_ripple.py"), str(study_folder),
         "--out", str(out)],
        capture_output=True, text=True, env=os.environ)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == str(out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The figure itself: 11 x 4 in at 110 dpi, and both gaits drawn in both panels, wave in
    # matplotlib's first colour (#1f77b4) and ripple in its second (#ff7f0e): their bars on the
    # left, their torque traces on the right.
    import matplotlib.image
    import numpy as np
    pixels = (matplotlib.image.imread(out)[:, :, :3] * 255).astype(int)
    assert pixels.shape[:2] == (440, 1210), pixels.shape
    for name, colour in (("wave", (31, 119, 180)), ("ripple", (255, 127, 14))):
        near = (np.abs(pixels - np.array(colour)).sum(axis=2) < 30)
        left, right = near[:, :605].sum(), near[:, 605:].sum()
        assert left > 500, f"{name}'s bars: {left} pixels of its colour"
        assert right > 100, f"{name}'s torque trace: {right} pixels of its colour"
