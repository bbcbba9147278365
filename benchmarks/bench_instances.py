"""Many small objects: luciole against one hand-written instanced draw, in the same run.

    python benchmarks/bench_instances.py [--quick] [--only WORD] [--counts 20000,100000]
                                         [--million] [--one-process] [--profile COUNT]
                                         [--culling COUNT]

Scenes (issue 17): ``N`` small boxes (12 triangles each) on a grid, one directional and four
point lights, 1280x720, read back every frame. Each row is one of

* ``one material, still``: N ``lc.Mesh`` nodes sharing a geometry and a material;
* ``own colours, still``: each mesh its own ``PhongMaterial`` (ambient ``0.2 c``, diffuse
  ``c``);
* ``moving``: every frame a Python loop sets ``mesh.translation`` of every mesh (the loop is
  inside the timed frame);
* the same three through one ``lc.InstancedMesh`` (arrays assigned every frame when moving),
  when luciole has it.

The baseline is the best simple code for these scenes: one instanced draw of all boxes with a
per-instance model matrix and colour (vertex attributes), the matrices computed in NumPy and
written to one buffer when they move, the same Phong equation and lights, back faces culled.
Each renderer runs in a process of its own (``instances_processes.py``; ``--one-process``
keeps both in this one), taking turns in blocks of frames (machine noise hits them alike);
medians.

Columns: ``frame`` is the wall time of one frame (render + read-back, and the update when
moving); ``cpu`` is the CPU time of the calling thread in that frame (``time.thread_time``):
Python plus what the driver does on that thread (llvmpipe runs its vertex stage and binning
there; fragments run on its worker threads), so the baseline's ``cpu`` is roughly the floor
the driver sets and luciole's excess over it is Python.

``--profile COUNT`` instead prints cProfile's top functions of luciole's still frame of
COUNT one-material meshes. ``--culling COUNT`` times an InstancedMesh of COUNT still boxes
with ``renderer.frustum_culling`` on and off (per-block culling), for a view of the whole
grid and one of a corner.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import statistics
import sys
import time

import instances_processes
import moderngl
import numpy as np
from baseline_phong import light_records

import luciole as lc
from luciole.gl.context import create_context

WIDTH, HEIGHT = 1280, 720
BOX = 0.12  # edge (m)
SPACING = 0.3  # grid step (m)

VERTEX = """
#version 330 core
in vec3 a_position; in vec3 a_normal;
in mat4 i_model; in vec3 i_color;
uniform mat4 u_view_projection;
out vec3 v_position; out vec3 v_normal; out vec3 v_color;
void main() {
    vec4 w = i_model * vec4(a_position, 1.0);
    v_position = w.xyz;
    v_normal = mat3(i_model) * a_normal;  // rigid motion and uniform scale: no inverse
    v_color = i_color;
    gl_Position = u_view_projection * w;
}
"""

FRAGMENT = """
#version 330 core
in vec3 v_position; in vec3 v_normal; in vec3 v_color;
struct DirLight { vec4 direction; vec4 ambient; vec4 diffuse; vec4 specular; };
struct PointLight { vec4 position_constant; vec4 ambient_linear; vec4 diffuse_quadratic;
                    vec4 specular; };
layout(std140) uniform DirLights { DirLight dir_lights[4]; };
layout(std140) uniform PointLights { PointLight point_lights[16]; };
uniform int u_dir_count; uniform int u_point_count;
uniform float u_ambient; uniform vec3 u_ks; uniform float u_shininess;
uniform vec3 u_camera;
out vec4 f_color;

vec3 phong(vec3 n, vec3 l, vec3 v, vec3 la, vec3 ld, vec3 ls, vec3 ka, vec3 kd) {
    float diff = max(dot(n, l), 0.0);
    float spec = pow(clamp(dot(v, reflect(-l, n)), 0.0, 1.0), u_shininess);
    return la * ka + diff * ld * kd + spec * ls * u_ks;
}

void main() {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_camera - v_position);
    vec3 ka = u_ambient * v_color, kd = v_color;
    vec3 color = vec3(0.0);
    for (int i = 0; i < u_dir_count; ++i) {
        DirLight L = dir_lights[i];
        color += phong(n, -L.direction.xyz, v, L.ambient.rgb, L.diffuse.rgb, L.specular.rgb,
                       ka, kd);
    }
    for (int i = 0; i < u_point_count; ++i) {
        PointLight L = point_lights[i];
        vec3 o = L.position_constant.xyz - v_position;
        float d = length(o);
        float att = 1.0 / (L.position_constant.w + L.ambient_linear.w * d
                           + L.diffuse_quadratic.w * d * d);
        color += att * phong(n, o / d, v, L.ambient_linear.rgb, L.diffuse_quadratic.rgb,
                             L.specular.rgb, ka, kd);
    }
    f_color = vec4(clamp(color, 0.0, 1.0), 1.0);
}
"""


class InstancedBoxes:
    """The hand-written baseline: every box in one instanced draw."""

    def __init__(self, ctx: moderngl.Context, geometry, positions, colors, lights):
        self.ctx = ctx
        self.program = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT)
        self.fbo = ctx.simple_framebuffer((WIDTH, HEIGHT))
        directional, point, _ = light_records(lights)
        self.blocks = []
        for binding, (name, records) in enumerate(
            (("DirLights", directional), ("PointLights", point))
        ):
            self.program[name].binding = binding
            block = ctx.buffer(reserve=16 * 4 * 16)
            block.write(np.asarray(records, "f4").tobytes())
            self.blocks.append(block)
        self.program["u_dir_count"].value = len(directional)
        self.program["u_point_count"].value = len(point)
        self.program["u_ambient"].value = 0.2
        self.program["u_ks"].value = (0.5, 0.5, 0.5)
        self.program["u_shininess"].value = 32.0
        vertices = np.hstack([geometry.positions, geometry.normals]).astype("f4")
        self.count = len(positions)
        self.matrices = np.zeros((self.count, 4, 4), np.float32)  # column-major rows
        self.matrices[:, 0, 0] = self.matrices[:, 1, 1] = self.matrices[:, 2, 2] = 1.0
        self.matrices[:, 3, 3] = 1.0
        self.model_buffer = ctx.buffer(reserve=self.count * 64)
        self.move(positions)
        self.color_buffer = ctx.buffer(np.asarray(colors, "f4").tobytes())
        self._owned = [ctx.buffer(vertices.tobytes()), ctx.buffer(geometry.indices.astype("u4"))]
        self.vao = ctx.vertex_array(
            self.program,
            [(self._owned[0], "3f 3f", "a_position", "a_normal"),
             (self.model_buffer, "16f/i", "i_model"), (self.color_buffer, "3f/i", "i_color")],
            self._owned[1],
        )  # fmt: skip

    def move(self, positions) -> None:
        """New translations: the matrices in NumPy, one buffer write."""
        self.matrices[:, 3, :3] = positions  # GL column-major: the translation is row 3
        self.model_buffer.write(self.matrices.tobytes())

    def render(self, view_projection, eye) -> np.ndarray:
        ctx, p = self.ctx, self.program
        self.fbo.use()
        self.fbo.clear(0.8, 0.8, 0.8, 1.0)
        ctx.enable_only(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        for binding, block in enumerate(self.blocks):
            block.bind_to_uniform_block(binding)
        p["u_view_projection"].write(view_projection.T.astype("f4").tobytes())
        p["u_camera"].value = tuple(eye)
        self.vao.render(instances=self.count)
        ctx.disable(moderngl.CULL_FACE)
        data = self.fbo.read(components=3, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(HEIGHT, WIDTH, 3)[::-1]

    def release(self) -> None:
        self.vao.release()
        for resource in (*self._owned, self.model_buffer, self.color_buffer, *self.blocks):
            resource.release()
        self.fbo.release()
        self.program.release()


def grid(count: int) -> np.ndarray:
    """(count, 3) box centres on a square grid in the y = 0 plane, centred on the origin."""
    side = int(np.ceil(np.sqrt(count)))
    i = np.arange(count)
    x = (i % side - (side - 1) / 2) * SPACING
    z = (i // side - (side - 1) / 2) * SPACING
    return np.column_stack([x, np.zeros(count), z])


def colours(count: int) -> np.ndarray:
    """A colour per box, spread over hues (linear RGB in [0.2, 1])."""
    rng = np.random.default_rng(17)
    return rng.uniform(0.2, 1.0, (count, 3))


def lights() -> list:
    out = [lc.DirectionalLight(direction=(-0.3, -1.0, -0.5), diffuse=0.6, specular=0.4)]
    for x, z, colour in ((-1, -1, (1, 0.4, 0.3)), (1, -1, (0.3, 1, 0.4)),
                         (-1, 1, (0.4, 0.5, 1)), (1, 1, (1, 1, 0.5))):  # fmt: skip
        out.append(lc.PointLight(position=(x * 0.3, 0.15, z * 0.3), diffuse=colour,
                                 specular=colour, ambient=0.05))  # fmt: skip
    return out


def camera_for(count: int) -> lc.PerspectiveCamera:
    half = np.sqrt(count) * SPACING / 2
    return lc.PerspectiveCamera(fov=45.0, position=(0, 1.6 * half, 1.9 * half),
                                target=(0, 0, 0), far=10 * half)  # fmt: skip


def scale_lights(scene_lights: list, count: int) -> None:
    """Point lights spread over the grid (a quarter of its width from the centre)."""
    half = np.sqrt(count) * SPACING / 2
    for light in scene_lights[1:]:
        x, _, z = light.translation
        light.translation = (np.sign(x) * half / 2, 0.5, np.sign(z) * half / 2)
        light.linear = 1.0 / half


def heights(base: np.ndarray, t: float) -> np.ndarray:
    """The moving rows' positions at frame ``t``: each box bobs on its own phase."""
    moved = base.copy()
    moved[:, 1] = 0.1 * np.sin(t + np.arange(len(base)) * 0.37)
    return moved


class Case:
    """One row's luciole side: a scene, its camera, and a frame (update + render)."""

    def __init__(self, count: int, kind: str, instanced: bool):
        self.count, self.kind, self.instanced = count, kind, instanced
        self.base = grid(count)
        self.colors = colours(count) if kind == "own colours" else np.ones((count, 3))
        self.box = lc.geometry.box(BOX, BOX, BOX)
        self.scene = lc.Scene(background=0.8)
        self.lights = lights()
        scale_lights(self.lights, count)
        for light in self.lights:
            self.scene.add(light)
        self.camera = camera_for(count)
        start = time.perf_counter()
        if instanced:
            material = lc.PhongMaterial(ambient=0.2, diffuse=1.0, specular=0.5, shininess=32.0)
            colors = self.colors if kind == "own colours" else None
            self.node = lc.InstancedMesh(self.box, material, positions=self.base, colors=colors)
            self.scene.add(self.node)
        else:
            shared = lc.PhongMaterial(ambient=0.2, diffuse=1.0, specular=0.5, shininess=32.0)
            self.meshes = []
            for position, colour in zip(self.base.tolist(), self.colors.tolist(), strict=True):
                material = shared
                if kind == "own colours":
                    c = np.asarray(colour)
                    material = lc.PhongMaterial(ambient=0.2 * c, diffuse=c, specular=0.5,
                                                shininess=32.0)  # fmt: skip
                mesh = lc.Mesh(self.box, material, translation=position)
                self.meshes.append(mesh)
                self.scene.add(mesh)
        self.build_s = time.perf_counter() - start
        self.t = 0.0

    def update(self) -> None:
        if self.kind != "moving":
            return
        self.t += 0.1
        moved = heights(self.base, self.t)
        if self.instanced:
            self.node.positions = moved
        else:
            for mesh, position in zip(self.meshes, moved.tolist(), strict=True):
                mesh.translation = position


class BaselineCase:
    def __init__(self, ctx, case: Case):
        self.case = case
        self.t = 0.0
        self.boxes = InstancedBoxes(ctx, case.box, case.base, case.colors, case.lights)
        self.view_projection = case.camera.projection_matrix(WIDTH / HEIGHT) @ (
            case.camera.view_matrix
        )
        self.eye = case.camera.world_position

    def frame(self) -> np.ndarray:
        if self.case.kind == "moving":
            self.t += 0.1
            self.boxes.move(heights(self.case.base, self.t))
        return self.boxes.render(self.view_projection, self.eye)


def timed(frame, frames: int) -> tuple[list[float], list[float]]:
    """Wall and calling-thread CPU milliseconds of each of ``frames`` calls."""
    walls, cpus = [], []
    for _ in range(frames):
        wall, cpu = time.perf_counter(), time.thread_time()
        frame()
        cpus.append((time.thread_time() - cpu) * 1000.0)
        walls.append((time.perf_counter() - wall) * 1000.0)
    return walls, cpus


def alternate(frames_of: dict, budget_s: float, rounds: int) -> dict:
    """Median (wall, cpu) ms per frame of each ``name -> frame()``, blocks taking turns."""
    for frame in frames_of.values():
        frame()  # warm-up: compile, upload
    probe = sum(timed(frame, 1)[0][0] for frame in frames_of.values()) / 1000.0
    block = max(2, min(20, round(budget_s * len(frames_of) / probe)))
    walls = {name: [] for name in frames_of}
    cpus = {name: [] for name in frames_of}
    for _ in range(rounds):
        for name, frame in frames_of.items():
            w, c = timed(frame, block)
            walls[name] += w
            cpus[name] += c
    return {n: (statistics.median(walls[n]), statistics.median(cpus[n])) for n in frames_of}


def translation_cost(case: Case) -> float:
    """Microseconds per ``mesh.translation = (x, y, z)`` (a list of three floats)."""
    moved = heights(case.base, 1.0).tolist()
    start = time.perf_counter()
    for mesh, position in zip(case.meshes, moved, strict=True):
        mesh.translation = position
    return (time.perf_counter() - start) * 1e6 / len(case.meshes)


def run_row(ctx, renderer, count, kind, instanced, budget_s, rounds) -> str:
    case = Case(count, kind, instanced)
    baseline = BaselineCase(ctx, case)

    def ours():
        case.update()
        return renderer.render(case.scene, case.camera)

    start = time.perf_counter()
    ours()
    first_s = time.perf_counter() - start
    medians = alternate({"luciole": ours, "baseline": baseline.frame}, budget_s, rounds)
    (ow, oc), (bw, bc) = medians["luciole"], medians["baseline"]
    diff = ""
    if kind != "moving":
        image = renderer.render(case.scene, case.camera)
        diff = str(int(np.abs(image.astype(int) - baseline.frame()).max()))
    name = f"{count:,} {'InstancedMesh' if instanced else 'lc.Mesh'}, {kind}"
    line = (f"{name:<42}{ow:>9.1f}{oc:>8.1f}{bw:>9.1f}{bc:>8.1f}{ow / bw:>7.2f}"
            f"{case.build_s:>8.2f}{first_s:>8.2f}{diff:>6}")  # fmt: skip
    if kind == "moving" and not instanced:
        line += f"   translation = {translation_cost(case):.1f} us"
    baseline.boxes.release()
    return line


def culling_rows(ctx, count: int, budget_s: float, rounds: int) -> None:
    """Per-block culling of one InstancedMesh of ``count`` still boxes: the frame with
    ``frustum_culling`` on and off, alternating, for a view of the whole grid (every block
    on screen: what the block test costs) and a view of one corner (most blocks off)."""
    renderer = lc.Renderer(WIDTH, HEIGHT, ctx=ctx)
    case = Case(count, "one material", True)
    half = np.sqrt(count) * SPACING / 2
    corner = lc.PerspectiveCamera(fov=30.0, position=half * np.array([-1.0, 0.2, -1.0]),
                                  target=half * np.array([-0.8, 0.0, -0.8]),
                                  far=half / 2)  # fmt: skip
    for name, camera in (("all blocks on screen", case.camera), ("a corner", corner)):

        def frame(on: bool, camera=camera):
            renderer.frustum_culling = on
            return renderer.render(case.scene, camera)

        medians = alternate({"on": lambda: frame(True), "off": lambda: frame(False)},
                            budget_s, rounds)  # fmt: skip
        frame(True)
        drawn, calls = renderer.stats["triangles"], renderer.stats["draw_calls"]
        (nw, nc), (fw, fc) = medians["on"], medians["off"]
        print(f"{count:,} InstancedMesh, {name:<22}{nw:>9.1f}{nc:>8.1f}{fw:>9.1f}{fc:>8.1f}"
              f"{nw / fw:>7.2f}   {drawn // 12:,} instances in {calls} draws")  # fmt: skip
    renderer.release()


def profile(ctx, count: int) -> None:
    renderer = lc.Renderer(WIDTH, HEIGHT, ctx=ctx)
    case = Case(count, "one material", False)
    renderer.render(case.scene, case.camera)
    profiler = cProfile.Profile()
    profiler.enable()
    for _ in range(5):
        renderer.render(case.scene, case.camera)
    profiler.disable()
    out = io.StringIO()
    pstats.Stats(profiler, stream=out).sort_stats("cumulative").print_stats(30)
    print(f"# cProfile, 5 still frames of {count:,} one-material meshes")
    print(out.getvalue())
    out = io.StringIO()
    pstats.Stats(profiler, stream=out).sort_stats("tottime").print_stats(20)
    print(out.getvalue())
    renderer.release()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames (a smoke run)")
    parser.add_argument("--only", help="run the rows whose name contains this word")
    parser.add_argument("--counts", default="20000,100000", help="comma-separated box counts")
    parser.add_argument("--million", action="store_true", help="add the 1,000,000 rows")
    parser.add_argument("--profile", type=int, help="profile luciole's still frame instead")
    parser.add_argument(
        "--pygfx",
        action="store_true",
        help="add pygfx's InstancedMesh to the InstancedMesh rows it can draw",
    )
    parser.add_argument(
        "--one-process",
        action="store_true",
        help="both renderers in this process (default: a process each)",
    )
    parser.add_argument("--culling", type=int, metavar="COUNT",
                        help="time culling by blocks of COUNT instances instead")  # fmt: skip
    args = parser.parse_args(argv)
    budget_s, rounds = (0.3, 2) if args.quick else (1.0, 4)
    ctx = create_context()
    if args.profile:
        profile(ctx, args.profile)
        return 0
    if args.culling:
        print(f"{'scene':<42}{'on':>9}{'cpu':>8}{'off':>9}{'cpu':>8}{'ratio':>7}")
        culling_rows(ctx, args.culling, budget_s, rounds)
        print("on / off = median ms per frame with renderer.frustum_culling on / off.")
        return 0
    renderer = lc.Renderer(WIDTH, HEIGHT, ctx=ctx)
    info = renderer.info()
    print(f"# {info['renderer']} | OpenGL {info['version']} | {WIDTH}x{HEIGHT}, read-back")
    if args.one_process:
        print(f"{'scene':<42}{'frame':>9}{'cpu':>8}{'base':>9}{'cpu':>8}{'ratio':>7}"
              f"{'build s':>8}{'first s':>8}{'diff':>6}")  # fmt: skip
    else:
        print("# each renderer in a process of its own, blocks of frames taking turns")
        print(instances_processes.header())
    instanced = hasattr(lc, "InstancedMesh")
    rows = []
    for count in (int(c) for c in args.counts.split(",")):
        for kind in ("one material", "own colours", "moving"):
            rows.append((count, kind, False))
            if instanced:
                rows.append((count, kind, True))
    if args.million and instanced:
        rows += [(1_000_000, "own colours", True), (1_000_000, "moving", True)]
    for count, kind, as_instances in rows:
        name = f"{count} {'InstancedMesh' if as_instances else 'lc.Mesh'} {kind}"
        if args.only and args.only not in name:
            continue
        if args.one_process:
            print(run_row(ctx, renderer, count, kind, as_instances, budget_s, rounds))
        else:
            print(
                instances_processes.run_row(count, kind, as_instances, budget_s, rounds, args.pygfx)
            )
        sys.stdout.flush()
    if not instanced:
        print("# InstancedMesh rows: luciole has no lc.InstancedMesh yet")
    print("frame = median ms per frame (update + render + read-back); cpu = calling thread's")
    print("CPU ms in that frame (Python + the driver's vertex stage); ratio = frame / base.")
    if not args.one_process:
        print("py = calling thread's CPU ms before any draw (setters and planning; the")
        print("baseline's NumPy update and buffer write).")
    print("build s = building and adding the nodes; first s = the first frame (uploads).")
    print("diff = largest 8-bit channel difference between luciole's image and the baseline's.")
    renderer.release()
    return 0


if __name__ == "__main__":
    sys.exit(main())
