#!/usr/bin/env python3
"""The layer check finds what it promises: run on tests/fixtures/layers, a
tree with one of each problem (a row listing a higher layer, a folder
without a row, an include of no file, an upward include, a cycle of
components), it must print exactly the lines of expected.txt and fail."""

import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
fixture = os.path.join(here, "fixtures", "layers")
run = subprocess.run(
    [sys.executable, os.path.join(here, "check_include_layers.py"), fixture],
    capture_output=True, text=True)
with open(os.path.join(fixture, "expected.txt"), encoding="utf-8") as f:
    expected = f.read()
if run.returncode != 1 or run.stdout != expected:
    print(f"exit {run.returncode} (expected 1); output:\n{run.stdout}"
          f"{run.stderr}expected:\n{expected}")
    sys.exit(1)
print("the check reports each of the fixture's problems")
