"""Points, sprites, the emitter and the dynamics solver, against a hand-written GL_POINTS pass.

    python benchmarks/bench_points.py [--quick]

Rows (1280x720, a perspective camera looking at a 20 m cube of random points; every frame
rendered and read back as RGB; blocks of frames alternate between luciole and the baseline,
median ms per frame):

1. 100,000 screen-size points (3 px, opaque squares).
2. 1,000,000 screen-size points (2 px).
3. 100,000 additive sprites (8 px, a 16x16 RGBA texture) sorted back to front each frame.

The baseline is the simplest correct code: one moderngl program (position, colour, size;
``gl_PointSize``), its buffer written once (row 3: sorted with NumPy and written each frame,
as luciole must), drawn into an RGBA8 texture with a depth texture, read back as RGB.
Then, on their own: an emitter at 10,000 particles a second (lifetime 2 s: 20,000 live),
ms per frame for its closed form and for the whole render; a DynamicSystem of 10,000
particles with gravity and a ground plane: solver steps per second and the bake time per
simulated second at dt = 1/120 s (with and without particle-particle collisions).
"""

from __future__ import annotations

import argparse
import statistics
import time

import moderngl
import numpy as np

import luciole as lc
from luciole.dynamics import DynamicSystem, Gravity, ParticleCollision, PlaneCollision
from luciole.gl.context import create_context

W, H = 1280, 720

BASELINE_VS = """
#version 330 core
uniform mat4 u_mvp;
in vec3 a_position;
in vec4 a_color;
in float a_size;
out vec4 v_color;
void main() {
    gl_Position = u_mvp * vec4(a_position, 1.0);
    gl_PointSize = a_size;
    v_color = a_color;
}
"""
BASELINE_FS = """
#version 330 core
uniform sampler2D u_sprite;
uniform int u_use_sprite;
in vec4 v_color;
out vec4 f_color;
void main() {
    vec4 c = v_color;
    if (u_use_sprite == 1) c *= texture(u_sprite, vec2(gl_PointCoord.x, 1.0 - gl_PointCoord.y));
    f_color = vec4(clamp(c.rgb, 0.0, 1.0) * c.a, c.a);
}
"""


class BaselinePoints:
    """The hand-written pass: one buffer, one program, GL_POINTS."""

    def __init__(self, ctx, positions, colors, sizes, mvp, view, *, sprite=None, sort=False):
        self.ctx = ctx
        self.program = ctx.program(vertex_shader=BASELINE_VS, fragment_shader=BASELINE_FS)
        self.program["u_mvp"].write(np.ascontiguousarray(mvp.T, np.float32).tobytes())
        self.records = np.empty(len(positions), [("p", "f4", 3), ("c", "f4", 4), ("s", "f4")])
        self.records["p"], self.records["c"], self.records["s"] = positions, colors, sizes
        self.buffer = ctx.buffer(self.records.tobytes())
        self.vao = ctx.vertex_array(self.program, [(self.buffer, "3f 4f 1f", "a_position",
                                                    "a_color", "a_size")])  # fmt: skip
        self.color = ctx.texture((W, H), 4)
        self.depth = ctx.depth_texture((W, H))
        self.fbo = ctx.framebuffer([self.color], self.depth)
        self.sort = sort
        self.view_z = view[2]
        self.sprite = None
        if sprite is not None:
            self.sprite = ctx.texture(sprite.shape[1::-1], 4, sprite[::-1].tobytes())
        self.program["u_use_sprite"].value = int(sprite is not None)

    def render(self):
        ctx = self.ctx
        if self.sort:
            z = self.records["p"].astype(np.float64) @ self.view_z[:3] + self.view_z[3]
            self.buffer.write(self.records[np.argsort(z, kind="stable")].tobytes())
        self.fbo.use()
        ctx.viewport = (0, 0, W, H)
        self.fbo.clear(0.1, 0.1, 0.1, 1.0, depth=1.0)
        ctx.enable_only(moderngl.DEPTH_TEST | moderngl.PROGRAM_POINT_SIZE)
        if self.sprite is not None:
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = moderngl.ONE, moderngl.ONE
            self.fbo.depth_mask = False
            self.sprite.use(13)
            self.program["u_sprite"].value = 13
        self.vao.render(moderngl.POINTS)
        self.fbo.depth_mask = True
        return np.frombuffer(self.fbo.read(components=3, alignment=1), np.uint8)


def spark_texture() -> np.ndarray:
    y, x = np.mgrid[0:16, 0:16]
    r = np.hypot(x - 7.5, y - 7.5) / 8.0
    image = np.zeros((16, 16, 4), np.uint8)
    image[..., :3] = 255
    image[..., 3] = np.clip((1.0 - r) * 255, 0, 255).astype(np.uint8)
    return image


def medians(renderers: dict, rounds: int, block: int) -> dict:
    for render in renderers.values():
        render()  # warm-up: compile, upload
    samples = {name: [] for name in renderers}
    for _ in range(rounds):
        for name, render in renderers.items():
            start = time.perf_counter()
            for _ in range(block):
                render()
            samples[name].append((time.perf_counter() - start) / block * 1000.0)
    return {name: statistics.median(values) for name, values in samples.items()}


def points_rows(ctx, quick: bool) -> list[tuple]:
    camera = lc.PerspectiveCamera(fov=50, position=(0, 0, 32), target=(0, 0, 0))
    view = camera.view_matrix
    mvp = camera.projection_matrix(W / H) @ view
    rng = np.random.default_rng(0)
    renderer = lc.Renderer(W, H, ctx=ctx)
    rows = []
    cases = [("100k points, 3 px", 100_000, 3.0, None), ("1M points, 2 px", 1_000_000, 2.0, None),
             ("100k additive sprites, sorted", 100_000, 8.0, spark_texture())]  # fmt: skip
    for label, count, size, sprite in cases:
        positions = rng.uniform(-10, 10, (count, 3)).astype(np.float32)
        colors = np.c_[
            rng.uniform(0.2, 1.0, (count, 3)), np.full(count, 0.8 if sprite is not None else 1.0)
        ].astype(np.float32)
        sizes = np.full(count, size, np.float32)
        scene = lc.Scene(background=(0.1, 0.1, 0.1))
        if sprite is None:
            scene.add(lc.Points(positions, colors, sizes))
        else:
            scene.add(lc.Points(positions, colors, sizes, sprite=lc.Texture(sprite),
                                blending="additive", sort="back_to_front"))  # fmt: skip
        baseline = BaselinePoints(ctx, positions, colors, sizes, mvp, view, sprite=sprite,
                                  sort=sprite is not None)  # fmt: skip
        result = medians({"luciole": lambda s=scene: renderer.render(s, camera),
                          "hand-written": baseline.render},
                         rounds=3 if quick else 7, block=2 if quick else 4)  # fmt: skip
        rows.append((label, result["luciole"], result["hand-written"]))
    renderer.release()
    return rows


def emitter_row(ctx, quick: bool) -> tuple:
    emitter = lc.ParticleEmitter(10_000, 2.0, velocity=(0, 5, 0), spread=25,
                                 gravity=(0, -9.81, 0), size=2.0, blending="additive")  # fmt: skip
    scene = lc.Scene(background=(0.1, 0.1, 0.1))
    scene.add(emitter)
    camera = lc.PerspectiveCamera(fov=50, position=(0, 2, 12), target=(0, 1, 0))
    renderer = lc.Renderer(W, H, ctx=ctx)
    frames = 10 if quick else 30
    start = time.perf_counter()
    for k in range(frames):
        emitter.frame_at(3.0 + k / 30)
    closed_form = (time.perf_counter() - start) / frames * 1000.0
    renderer.render(scene, camera, time=3.0)
    start = time.perf_counter()
    for k in range(frames):
        renderer.render(scene, camera, time=3.0 + k / 30)
    render = (time.perf_counter() - start) / frames * 1000.0
    renderer.release()
    return emitter.frame_at(3.0).count, closed_form, render


def dynamics_rows(quick: bool) -> list[tuple]:
    rows = []
    for label, collide in (("gravity + plane", False), ("+ particle collisions", True)):
        system = DynamicSystem(dt=1 / 120)
        rng = np.random.default_rng(1)
        system.add_particles(rng.uniform(-5, 5, (10_000, 3)) + (0, 6, 0), radii=0.03)
        system.add_force(Gravity())
        system.add_collision(PlaneCollision())
        if collide:
            system.add_collision(ParticleCollision(0.5))
        seconds = 0.25 if quick else 1.0
        start = time.perf_counter()
        system.bake(seconds)
        elapsed = time.perf_counter() - start
        rows.append((label, round(seconds * 120) / elapsed, elapsed / seconds))
    return rows


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames (a smoke run)")
    args = parser.parse_args(argv)
    ctx = create_context()
    print(f"{W}x{H}, {ctx.info['GL_RENDERER']}")
    print(f"{'points':<32} {'luciole ms':>11} {'hand-written ms':>16} {'ratio':>6}")
    for label, ours, theirs in points_rows(ctx, args.quick):
        print(f"{label:<32} {ours:>11.1f} {theirs:>16.1f} {ours / theirs:>6.2f}")
    live, closed, render = emitter_row(ctx, args.quick)
    print(f"\nemitter 10,000/s, {live} live: closed form {closed:.1f} ms, render {render:.1f} ms")
    print(f"\n{'dynamics, 10,000 particles':<32} {'steps/s':>9} {'bake s per s':>13}")
    for label, steps, bake in dynamics_rows(args.quick):
        print(f"{label:<32} {steps:>9.0f} {bake:>13.2f}")
    ctx.release()


if __name__ == "__main__":
    main()
