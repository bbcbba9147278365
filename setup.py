"""Build hook: the wheel carries the repository's example scenes as package data.

``examples/`` stays at the top of the repository (the README, the tests and the docs read it
there); a wheel gets a copy in ``luciole/examples/``, which ``luciole examples`` and
``example:NAME`` read (:mod:`luciole.example_files`). Everything else is in pyproject.toml.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

EXAMPLES = Path(__file__).resolve().parent / "examples"
#: What is shipped: the scene files and the assets they read (not the notebook).
EXAMPLE_FILES = ("*.toml", "*.py", "assets/*")


class BuildWithExamples(build_py):
    """build_py, then examples/ copied into the built package (not for editable installs,
    which read the checkout's examples/ directly)."""

    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return
        target = Path(self.build_lib) / "luciole" / "examples"
        for pattern in EXAMPLE_FILES:
            for source in sorted(EXAMPLES.glob(pattern)):
                if source.is_file():
                    copy = target / source.relative_to(EXAMPLES)
                    copy.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copyfile(source, copy)


setup(cmdclass={"build_py": BuildWithExamples})
