"""The web page's frame rate against three.js drawing the same scene, in the same Chromium.

    python benchmarks/bench_web.py [--quick] [--shadows] [--size WxH] [--profile]

The report's practical-6 scene (two monkey heads, a floor, four lights) exported with
``export_html`` (4x MSAA) and rebuilt with three.js (``peer_threejs.py``: npm's ``three``,
installed into ``benchmarks/.web_peers/``, which git ignores), both pages served from
localhost to the Chromium the browser tests drive (Debian's, WebGL2 on SwiftShader, no GPU;
Playwright), 640x360. Without ``--shadows`` no light casts shadows on either side.

Columns, each page in turn for a block of frames, rounds alternating:

* ``fps``: frames a second of a ``requestAnimationFrame`` loop drawing one frame per
  callback with the camera orbiting (what a user dragging the view sees, the browser's
  compositing included);
* ``ms finished``: median ms of one frame followed by a one-pixel ``readPixels`` (the
  drawing alone, compositing left out);
* ``CPU ms``: the browser's processes' CPU time per frame of that loop (SwiftShader runs
  in its GPU process): on a loaded machine less noisy than wall time.

``--profile`` then counts, per frame, the WebGL calls of each page (draws, blits, texture
uploads, uniform calls) and times each kind of call with ``finish()`` around it: where the
frame goes.
"""

from __future__ import annotations

import argparse
import functools
import http.server
import statistics
import sys
import threading
from pathlib import Path

from peer_scene import describe_frame
from peer_threejs import THREE_VERSION, install_three, write_page

import luciole as lc
from luciole.io.scene_file import load_scene
from luciole.web.export import pivot_distance

ROOT = Path(__file__).resolve().parent.parent
FOLDER = Path(__file__).resolve().parent / ".web_peers"
CHROMIUM_ARGS = ("--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist")

#: How each page draws one frame with the camera turned by `angle` radians.
FRAME = {
    "luciole": """(angle) => { const p = window.luciole;
        if (!p.orbit.active) { p.orbit.start(p.lastCamera); p.yaw0 = p.orbit.yaw; }
        p.orbit.yaw = p.yaw0 + angle; p.frame(); }""",
    "three.js": "(angle) => window.bench.frame(angle)",
}
CONTEXT = {"luciole": "window.luciole.renderer.gl", "three.js": "window.bench.gl"}

RAF_LOOP = """async ([seconds, step]) => {
  const frame = %s;
  return await new Promise((resolve) => {
    let n = 0, start = null;
    const tick = (now) => {
      if (start === null) start = now;
      frame(n * step); n += 1;
      if (now - start < seconds * 1000) requestAnimationFrame(tick);
      else resolve([n - 1, now - start]);
    };
    requestAnimationFrame(tick);
  });
}"""

FINISHED_LOOP = """([count, step]) => {
  const frame = %s, gl = %s, pixel = new Uint8Array(4), times = [];
  for (let i = 0; i < count; i++) {
    const t0 = performance.now();
    frame(i * step);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    times.push(performance.now() - t0);
  }
  return times;
}"""

PROFILE = """([count, step]) => {
  const frame = %s, gl = %s;
  // finish() does not wait in Chromium; a one-pixel read of a framebuffer of our own does.
  const syncTarget = gl.createFramebuffer(), syncTexture = gl.createTexture();
  const pixel = new Uint8Array(4);
  gl.bindTexture(gl.TEXTURE_2D, syncTexture);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, 1, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE, null);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, syncTarget);
  gl.framebufferTexture2D(gl.READ_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, syncTexture, 0);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
  gl.bindTexture(gl.TEXTURE_2D, null);
  const kinds = { draw: /^draw/, blit: /^blitFramebuffer$/, upload: /^tex(Sub)?Image/,
                  uniform: /^uniform/, clear: /^clear$/, program: /^useProgram$/,
                  state: new RegExp("^(enable|disable|bind\\\\w+|activeTexture|viewport|"
                    + "depth\\\\w+|cull\\\\w+|frontFace|blend\\\\w+|vertexAttrib\\\\w+)$") };
  const stats = {}, originals = {};
  const sync = () => {
    const read = gl.getParameter(gl.READ_FRAMEBUFFER_BINDING);
    originals.bindFramebuffer.call(gl, gl.READ_FRAMEBUFFER, syncTarget);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    originals.bindFramebuffer.call(gl, gl.READ_FRAMEBUFFER, read);
  };
  for (const name in gl) {
    if (typeof gl[name] !== "function") continue;
    const kind = Object.keys(kinds).find((k) => kinds[k].test(name));
    if (!kind) continue;
    originals[name] = gl[name];
    stats[kind] = stats[kind] || { calls: 0, ms: 0 };
    const timed = kind === "draw" || kind === "blit" || kind === "upload" || kind === "clear";
    gl[name] = function (...args) {
      stats[kind].calls += 1;
      if (!timed) return originals[name].apply(gl, args);
      sync();
      const t0 = performance.now();
      const out = originals[name].apply(gl, args);
      sync();
      stats[kind].ms += performance.now() - t0;
      return out;
    };
  }
  const t0 = performance.now();
  for (let i = 0; i < count; i++) { frame(i * step); sync(); }
  const total = performance.now() - t0;
  for (const name in originals) gl[name] = originals[name];
  for (const kind in stats) { stats[kind].calls /= count; stats[kind].ms /= count; }
  stats.total = { calls: 0, ms: total / count };
  return stats;
}"""


def chromium_cpu_s() -> float:
    """CPU seconds so far of this process's descendants (the browser's processes, its GPU
    process doing SwiftShader's work included): less disturbed by a loaded machine than
    wall time."""
    import psutil

    total = 0.0
    for child in psutil.Process().children(recursive=True):
        try:
            times = child.cpu_times()
        except psutil.Error:
            continue
        total += times.user + times.system
    return total


def serve(folder: Path):
    """A localhost HTTP server for ``folder`` on a free port, in a daemon thread."""
    handler = functools.partial(QuietHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args) -> None:  # noqa: D102 - no request log on the table
        pass


def prepare(size, shadows: bool) -> dict[str, str]:
    """Both pages in FOLDER; returns their file names."""
    install_three(FOLDER)
    loaded = load_scene(ROOT / "examples" / "practical6.toml")
    scene, camera = loaded.scene, loaded.camera
    if not shadows:
        for light in scene.lights():
            light.cast_shadow = False
    lc.evaluate_scene(scene, 0.0)
    with_warnings = lc.export_html(scene, camera, FOLDER / "luciole.html", size=size, samples=4)
    for message in with_warnings:
        print(f"  (luciole page: {message})")
    peer = describe_frame(scene, camera, *size)
    write_page(FOLDER, peer, pivot_distance(scene, camera))
    return {"luciole": "luciole.html", "three.js": "threejs.html"}


def open_pages(browser, base: str, files: dict[str, str], size):
    pages = {}
    for name, file in files.items():
        page = browser.new_page(viewport={"width": size[0] + 40, "height": size[1] + 120})
        errors: list[str] = []
        page.on("pageerror", lambda error, errors=errors: errors.append(str(error)))
        page.goto(f"{base}/{file}?still=1")
        page.wait_for_function(
            "document.body.dataset.ready === '1' || document.body.dataset.error !== undefined",
            timeout=60000,
        )
        if errors or page.evaluate("document.body.dataset.error"):
            raise RuntimeError(f"{name}: {errors or page.evaluate('document.body.dataset.error')}")
        pages[name] = page
    return pages


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter blocks, fewer rounds")
    parser.add_argument("--shadows", action="store_true", help="lights cast shadows (both)")
    parser.add_argument("--size", default="640x360")
    parser.add_argument("--profile", action="store_true", help="where each page's frame goes")
    parser.add_argument("--screenshots", type=Path, help="save each page's canvas here")
    args = parser.parse_args(argv)
    size = tuple(int(v) for v in args.size.lower().split("x"))
    try:
        from playwright.sync_api import sync_playwright

        from test_web_browser import chromium_path
    except ImportError as exc:
        print(f"bench_web: needs the 'web' extra and tests/ on the path ({exc})")
        return 1
    executable = chromium_path()
    if executable is None:
        print("bench_web: no system Chromium (Debian: apt-get install chromium)")
        return 1
    files = prepare(size, args.shadows)
    server = serve(FOLDER)
    base = f"http://127.0.0.1:{server.server_address[1]}"
    seconds, rounds = (1.5, 3) if args.quick else (3.0, 5)
    step = 0.02
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS)
        pages = open_pages(browser, base, files, size)
        if args.screenshots:
            args.screenshots.mkdir(parents=True, exist_ok=True)
            for name, page in pages.items():
                selector = "#peer" if name == "three.js" else "#luciole"
                page.locator(selector).screenshot(path=str(args.screenshots / f"{name}.png"))
        fps: dict[str, list[float]] = {name: [] for name in pages}
        finished: dict[str, list[float]] = {name: [] for name in pages}
        cpu: dict[str, list[float]] = {name: [] for name in pages}
        for name, page in pages.items():  # warm-up: programs compiled, caches filled
            page.evaluate(RAF_LOOP % FRAME[name], [0.5, step])
        for _ in range(rounds):
            for name, page in pages.items():
                frames, ms = page.evaluate(RAF_LOOP % FRAME[name], [seconds, step])
                fps[name].append(1000.0 * frames / ms)
                count = max(3, round(seconds * 1000 / 4 / (ms / max(frames, 1))))
                before = chromium_cpu_s()
                finished[name] += page.evaluate(
                    FINISHED_LOOP % (FRAME[name], CONTEXT[name]), [count, step]
                )
                cpu[name].append(1000.0 * (chromium_cpu_s() - before) / count)
        profiles = {}
        if args.profile:
            for name, page in pages.items():
                profiles[name] = page.evaluate(PROFILE % (FRAME[name], CONTEXT[name]), [10, step])
        version = browser.version
        browser.close()
    server.shutdown()
    shadows = "shadows on" if args.shadows else "no shadows"
    print(f"practical-6, {size[0]}x{size[1]}, 4x MSAA, {shadows}; Chromium {version} "
          f"(SwiftShader); three.js {THREE_VERSION}; {rounds} rounds")  # fmt: skip
    print(f"{'page':<10} {'fps (rAF)':>18} {'ms finished':>12} {'CPU ms':>8}")
    for name in pages:
        low, high = min(fps[name]), max(fps[name])
        print(f"{name:<10} {statistics.median(fps[name]):7.1f} ({low:4.1f}-{high:4.1f})"
              f" {statistics.median(finished[name]):12.1f}"
              f" {statistics.median(cpu[name]):8.1f}")  # fmt: skip
    ratio = statistics.median(fps["luciole"]) / statistics.median(fps["three.js"])
    time_ratio = statistics.median(finished["luciole"]) / statistics.median(finished["three.js"])
    cpu_ratio = statistics.median(cpu["luciole"]) / statistics.median(cpu["three.js"])
    print(
        f"luciole / three.js: {ratio:.2f}x the frame rate, {time_ratio:.2f}x the finished "
        f"time, {cpu_ratio:.2f}x the browser's CPU time per finished frame"
    )
    for name, stats in profiles.items():
        print(f"\n{name}: per frame (draw, blit, upload, clear timed with a sync before and after)")
        for kind, value in sorted(stats.items(), key=lambda kv: -kv[1]["ms"]):
            print(f"  {kind:<8} {value['calls']:7.1f} calls {value['ms']:8.2f} ms")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT / "tests"))
    sys.exit(main())
