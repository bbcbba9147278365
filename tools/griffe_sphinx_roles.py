"""A griffe extension for the docs site: Sphinx roles in docstrings shown as code.

luciole's numpydoc docstrings use Sphinx cross-reference roles (``:class:`~luciole.Scene```,
``:func:`load_scene```), which Markdown would print literally. Each becomes inline code of
the name as Sphinx would display it (``~`` keeps the last component). Named in mkdocs.yml.
"""

from __future__ import annotations

import re

import griffe

ROLE = re.compile(r":(?:py:)?(?:class|func|meth|attr|mod|data|obj|exc|const):`(~?)([^`]+)`")


def as_code(match: re.Match) -> str:
    short, target = match.groups()
    target = target.strip()
    if "<" in target and target.endswith(">"):  # :class:`text <target>`
        return f"`{target.split('<', 1)[0].strip()}`"
    return f"`{target.rsplit('.', 1)[-1] if short else target}`"


class SphinxRoles(griffe.Extension):
    """Rewrites each object's docstring once, when griffe loads it."""

    def on_instance(self, *, obj: griffe.Object, **kwargs) -> None:
        if obj.docstring is not None:
            obj.docstring.value = ROLE.sub(as_code, obj.docstring.value)
