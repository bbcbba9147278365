"""Compiling composed GLSL programs, caching them, and reporting errors with file and line."""

from __future__ import annotations

import moderngl

from luciole.errors import ShaderError
from luciole.shaders.compose import ComposedSource, compose, explain_compiler_log


class ProgramCache:
    """Programs by (vertex file, fragment file, defines); compiled once per context."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self._programs: dict[tuple, moderngl.Program] = {}

    def get(self, vertex: str, fragment: str, defines: dict | None = None) -> moderngl.Program:
        key = (vertex, fragment, tuple(sorted((defines or {}).items())))
        program = self._programs.get(key)
        if program is None:
            program = self._programs[key] = build_program(self.ctx, vertex, fragment, defines)
        return program

    def reload(self) -> None:
        """Recompile every cached program from disk; on error keep all the old programs."""
        fresh = {key: build_program(self.ctx, *key[:2], dict(key[2])) for key in self._programs}
        for old in self._programs.values():
            old.release()
        self._programs = fresh

    def release(self) -> None:
        for program in self._programs.values():
            program.release()
        self._programs.clear()


def build_program(
    ctx: moderngl.Context, vertex: str, fragment: str, defines: dict | None = None
) -> moderngl.Program:
    """Compile and link ``programs/<vertex>`` with ``programs/<fragment>``."""
    vs = compose(vertex, defines)
    fs = compose(fragment, defines)
    if defines and defines.get("UNROLL_LIGHT_LOOPS"):
        fs = _light_loops_written_out(fs, defines)
    try:
        return ctx.program(vertex_shader=vs.text, fragment_shader=fs.text)
    except moderngl.Error as exc:
        raise ShaderError(_describe(str(exc), vertex, fragment, vs, fs)) from None


def _describe(log: str, vertex: str, fragment: str, vs: ComposedSource, fs: ComposedSource) -> str:
    stage_sources = [vs, fs]
    lowered = log.lower()
    if "vertex_shader" in lowered or "vertex shader" in lowered:
        stage_sources = [vs]
    elif "fragment_shader" in lowered or "fragment shader" in lowered:
        stage_sources = [fs]
    detail = explain_compiler_log(log, stage_sources)
    return f"GLSL program {vertex} + {fragment} failed to build:\n{detail}"


def _light_loops_written_out(source: ComposedSource, defines: dict) -> ComposedSource:
    """``source`` with its ``@unroll`` light loops written out for the compiled counts (the
    web page's :func:`~luciole.web.unroll.unroll_loops`): the shadow mask's variants need each
    record's index to be a literal, or llvmpipe keeps the masked lights' lookups."""
    from luciole.web.unroll import unroll_loops

    counts = {
        "DIRECTIONAL_LOOP_COUNT": int(defines["LIGHT_DIRECTIONAL_COUNT"]),
        "POINT_LOOP_COUNT": int(defines["LIGHT_POINT_COUNT"]),
        "SPOT_LOOP_COUNT": int(defines["LIGHT_SPOT_COUNT"]),
    }
    return ComposedSource(unroll_loops(source.text, counts), source.files)
