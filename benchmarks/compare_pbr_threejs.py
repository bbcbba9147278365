"""luciole's StandardMaterial against three.js's MeshStandardMaterial, side by side.

    python benchmarks/compare_pbr_threejs.py [--size WxH] [--out DIR] [--picture PNG]

Two scenes of ``examples/pbr_spheres.py``'s spheres (gold metals on top, a red dielectric
below, roughness 0.05 to 1 from left to right), Khronos PBR Neutral tone mapping, sRGB:

* ``room``: the example as it is (``lc.cube_textures.room(64)`` as ``scene.environment``,
  intensity 0.8, one warm directional light), at exposure 0;
* ``lights``: no environment; a point light (quadratic falloff) and a spot light.

Each is drawn by ``luciole render`` (the desktop renderer, llvmpipe), by luciole's web page
and by three.js (``peer_threejs_pbr.py``: npm's ``three``, the version ``bench_web.py``
installs into ``benchmarks/.web_peers/``), both pages in the Chromium the browser tests
drive (SwiftShader), 4x MSAA everywhere. Printed: for page vs desktop (luciole's own
tolerance) and three.js vs desktop (a peer comparison: how far the two renderers' readings
of the same material are, not a tolerance), the mean and 99th percentile of the absolute
differences over all channel values, and per sphere (its disc less a rim of 15 %) the
mean, 99th percentile and mean signed difference (three.js minus luciole). The images go to
``--out`` and one picture (desktop | page | three.js | |three.js - desktop| x 4 per scene)
to ``--picture`` (scaled to ``--picture-width``; the numbers are the full size's).
"""

from __future__ import annotations

import argparse
import importlib.util
import io
import sys
from pathlib import Path

import numpy as np
from bench_web import CHROMIUM_ARGS, FOLDER, serve
from peer_threejs import THREE_VERSION, install_three
from peer_threejs_pbr import scene_json, write_page
from PIL import Image

import luciole as lc

ROOT = Path(__file__).resolve().parent.parent
TONE_MAPPING, COLORSPACE = "neutral", "srgb"


def _example():
    path = ROOT / "examples" / "pbr_spheres.py"
    spec = importlib.util.spec_from_file_location("pbr_spheres_example", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def scenes():
    """name -> (scene, camera, [(label, centre, radius)] of the spheres)."""
    example = _example()
    out = {}
    for name in ("room", "lights"):
        scene, camera = example.build_scene()
        camera = lc.PerspectiveCamera(
            fov=camera.fov, position=camera.world_matrix[:3, 3], target=(0.0, 0.0, 0.0)
        )  # exposure 0, not animated
        if name == "lights":
            scene.environment = None
            for light in list(scene.lights()):
                scene.remove(light)
            scene.add(lc.PointLight(position=(-2.0, 1.5, 2.5), diffuse=(2.2, 2.0, 1.8),
                                    quadratic=0.08))  # fmt: skip
            scene.add(lc.SpotLight(position=(2.5, 2.0, 3.0), direction=(-0.5, -0.45, -0.6),
                                   diffuse=(1.2, 1.4, 2.0), linear=0.15, inner_angle=25.0,
                                   outer_angle=40.0))  # fmt: skip
        spheres = []
        for mesh in scene.meshes():
            m = mesh.material
            kind = "metal" if m.metallic > 0.5 else "dielectric"
            spheres.append((f"{kind} r={m.roughness:g}", mesh.world_matrix[:3, 3], 0.42))
        out[name] = (scene, camera, spheres)
    return out


def sphere_masks(camera, spheres, size) -> list[np.ndarray]:
    """Each sphere's disc on screen, less a rim of 15 % (edges are each rasterizer's own)."""
    width, height = size
    clip = camera.projection_matrix(width / height) @ camera.view_matrix
    view = camera.view_matrix
    y, x = np.mgrid[0:height, 0:width] + 0.5
    masks = []
    for _, centre, radius in spheres:
        p = clip @ np.append(centre, 1.0)
        sx, sy = (p[0] / p[3] * 0.5 + 0.5) * width, (0.5 - p[1] / p[3] * 0.5) * height
        depth = -(view @ np.append(centre, 1.0))[2]
        focal = clip[1, 1] * height / 2.0  # pixels per unit at depth 1
        r = 0.85 * radius * focal / depth
        masks.append((x - sx) ** 2 + (y - sy) ** 2 <= r * r)
    return masks


def screenshot(browser, url: str, size) -> np.ndarray:
    page = browser.new_page(viewport={"width": size[0] + 40, "height": size[1] + 160})
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.goto(url)
    page.wait_for_function(
        "document.body.dataset.ready === '1' || document.body.dataset.error !== undefined",
        timeout=120000,
    )
    failure = page.evaluate("document.body.dataset.error")
    if errors or failure:
        raise RuntimeError(f"{url}: {errors or failure}")
    box = page.locator("canvas").first.bounding_box()
    clip = {"x": box["x"], "y": box["y"], "width": size[0], "height": size[1]}
    png = page.screenshot(clip=clip, timeout=120000)
    page.close()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def stats(a: np.ndarray, b: np.ndarray, mask=None) -> tuple[float, float, float]:
    """(mean |a - b|, 99th percentile of |a - b|, mean a - b) over channel values, /255."""
    d = a.astype(np.float64) - b.astype(np.float64)
    if mask is not None:
        d = d[mask]
    return float(np.abs(d).mean()), float(np.percentile(np.abs(d), 99)), float(d.mean())


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="480x270")
    parser.add_argument("--out", type=Path, default=FOLDER / "pbr_compare")
    parser.add_argument("--picture", type=Path, help="the side-by-side picture (PNG)")
    parser.add_argument(
        "--picture-width",
        type=int,
        default=1280,
        help="the picture's width in pixels (0: as rendered)",
    )
    args = parser.parse_args(argv)
    size = tuple(int(v) for v in args.size.lower().split("x"))
    from playwright.sync_api import sync_playwright

    sys.path.insert(0, str(ROOT / "tests"))
    from test_web_browser import chromium_path

    install_three(FOLDER)
    args.out.mkdir(parents=True, exist_ok=True)
    server = serve(FOLDER)
    base = f"http://127.0.0.1:{server.server_address[1]}"
    rows, pictures = [], []
    print(f"three.js {THREE_VERSION} (npm), Chromium {chromium_path()}, {size[0]}x{size[1]}, "
          f"4x MSAA, tone mapping {TONE_MAPPING}, {COLORSPACE}")  # fmt: skip
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_ARGS)
        for name, (scene, camera, spheres) in scenes().items():
            desktop = lc.render(scene, camera, *size, samples=4, colorspace=COLORSPACE,
                                tone_mapping=TONE_MAPPING)  # fmt: skip
            lc.export_html(scene, camera, FOLDER / f"luciole_pbr_{name}.html", size=size,
                           samples=4, colorspace=COLORSPACE, tone_mapping=TONE_MAPPING)  # fmt: skip
            page = screenshot(browser, f"{base}/luciole_pbr_{name}.html?still=1", size)
            data = scene_json(scene, camera, size, tone_mapping=TONE_MAPPING,
                              colorspace=COLORSPACE, exposure=camera.exposure)  # fmt: skip
            write_page(FOLDER, data)
            three = screenshot(browser, f"{base}/threejs_pbr.html", size)
            for label, image in (("desktop", desktop), ("page", page), ("threejs", three)):
                Image.fromarray(image).save(args.out / f"{name}_{label}.png")
            print(
                f"\n[{name}]  page vs desktop: mean {stats(page, desktop)[0]:.2f}, "
                f"p99 {stats(page, desktop)[1]:.0f};  three.js vs desktop: mean "
                f"{stats(three, desktop)[0]:.2f}, p99 {stats(three, desktop)[1]:.0f} (/255)"
            )
            print(
                f"  {'sphere':<20} {'page mean':>9} {'three mean':>10} {'three p99':>9} "
                f"{'three - luciole':>15}"
            )
            for (label, _, _), mask in zip(spheres, sphere_masks(camera, spheres, size),
                                           strict=True):  # fmt: skip
                p_mean = stats(page, desktop, mask)[0]
                t_mean, t_p99, t_signed = stats(three, desktop, mask)
                rows.append((name, label, p_mean, t_mean, t_p99, t_signed))
                print(f"  {label:<20} {p_mean:9.2f} {t_mean:10.2f} {t_p99:9.0f} {t_signed:+15.2f}")
            diff = np.clip(np.abs(three.astype(int) - desktop.astype(int)) * 4, 0, 255)
            pictures.append(np.concatenate([desktop, page, three, diff.astype(np.uint8)], axis=1))
        browser.close()
    server.shutdown()
    if args.picture:
        args.picture.parent.mkdir(parents=True, exist_ok=True)
        picture = Image.fromarray(np.concatenate(pictures, axis=0))
        if args.picture_width and picture.width > args.picture_width:  # a smaller file
            height = round(picture.height * args.picture_width / picture.width)
            picture = picture.resize((args.picture_width, height), Image.LANCZOS)
        picture.save(args.picture, optimize=True)
        print(f"\nwrote {args.picture}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
