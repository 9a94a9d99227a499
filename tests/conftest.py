"""Test-suite settings.

On CI (``CI`` set) hypothesis runs derandomized: the same examples on every run, so a
submission is judged on its code, not on the draw. Locally it explores new examples each run.
"""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    settings.load_profile("ci")
