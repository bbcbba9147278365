"""What a frame draws, as data (NumPy, no GL): the plan that :mod:`luciole.gl` executes with
moderngl and :mod:`luciole.web` writes into a page.

Import its modules as ``from luciole.render import frame_state`` or
``from luciole.render.frame_state import FrameState``: the attribute ``luciole.render`` is the
public function :func:`luciole.render`, not this package.
"""
