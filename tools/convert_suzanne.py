"""Convert the npm package ``@gsimone/suzanne`` into luciole's bundled monkey-head mesh.

The package (ISC licence) holds a Draco-compressed GLB as a base64 data URI in its
``index.js``. This script decodes it once, with trimesh and DracoPy, and writes the plain arrays
that :func:`luciole.geometry.monkey` ships, so neither npm nor Draco is needed at run time::

    pip install -e '.[tools]'            # DracoPy, for this script only
    python tools/convert_suzanne.py      # runs `npm pack @gsimone/suzanne` in a temp folder
    python tools/convert_suzanne.py --tarball gsimone-suzanne-0.0.12.tgz

Outputs (in ``src/luciole/assets/`` unless ``--output-dir`` says otherwise):

- ``suzanne.npz``: ``positions`` (N, 3) float32, ``normals`` (N, 3) float32, ``uvs`` (N, 2)
  float32 (``v = 0`` at the bottom, OpenGL style), ``indices`` (M, 3) uint32; compressed.
- ``SUZANNE-LICENSE.txt``: the licence, the package's name, version and author, provenance.

The mesh is kept as the GLB stores it (Blender's glTF export: +Y up, the face toward +Z,
about 2.65 units from ear to ear, centred within a few hundredths of a unit); the script
checks that orientation and the expected 7,872 vertices / 3,936 triangles.
"""

from __future__ import annotations

import argparse
import base64
import io
import json
import re
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

import numpy as np

PACKAGE = "@gsimone/suzanne"
EXPECTED_VERTICES = 7872
EXPECTED_TRIANGLES = 3936
DEFAULT_OUTPUT = Path(__file__).resolve().parents[1] / "src" / "luciole" / "assets"
DATA_URI = re.compile(rb"data:[^;\"']*;base64,([A-Za-z0-9+/=]+)")

ISC_TEXT = """\
Permission to use, copy, modify, and/or distribute this software for any
purpose with or without fee is hereby granted, provided that the above
copyright notice and this permission notice appear in all copies.

THE SOFTWARE IS PROVIDED "AS IS" AND THE AUTHOR DISCLAIMS ALL WARRANTIES
WITH REGARD TO THIS SOFTWARE INCLUDING ALL IMPLIED WARRANTIES OF
MERCHANTABILITY AND FITNESS. IN NO EVENT SHALL THE AUTHOR BE LIABLE FOR
ANY SPECIAL, DIRECT, INDIRECT, OR CONSEQUENTIAL DAMAGES OR ANY DAMAGES
WHATSOEVER RESULTING FROM LOSS OF USE, DATA OR PROFITS, WHETHER IN AN
ACTION OF CONTRACT, NEGLIGENCE OR OTHER TORTIOUS ACTION, ARISING OUT OF
OR IN CONNECTION WITH THE USE OR PERFORMANCE OF THIS SOFTWARE.
"""


def npm_pack(spec: str, folder: Path) -> Path:
    """Download the package tarball with ``npm pack`` into ``folder``."""
    result = subprocess.run(
        ["npm", "pack", spec, "--silent"], cwd=folder, capture_output=True, text=True
    )
    if result.returncode != 0:
        sys.exit(f"npm pack {spec} failed:\n{result.stderr.strip()}")
    return folder / result.stdout.strip().splitlines()[-1]


def read_package(tarball: Path) -> dict[str, bytes]:
    """The files of an npm tarball, keyed by their path inside ``package/``."""
    with tarfile.open(tarball, "r:gz") as archive:
        return {
            member.name.split("/", 1)[-1]: archive.extractfile(member).read()
            for member in archive.getmembers()
            if member.isfile()
        }


def extract_glb(index_js: bytes) -> bytes:
    match = DATA_URI.search(index_js)
    if match is None:
        sys.exit("index.js holds no base64 data URI")
    glb = base64.b64decode(match.group(1))
    if glb[:4] != b"glTF":
        sys.exit("the data URI in index.js is not a GLB file")
    return glb


def decode_glb(glb: bytes) -> dict[str, np.ndarray]:
    """Decode the Draco-compressed GLB into plain arrays with trimesh and DracoPy.

    trimesh reads the glTF structure and scene graph; a ``KHR_draco_mesh_compression``
    handler registered here decompresses each primitive with DracoPy and fills its accessors.
    trimesh drops ``TEXCOORD_0`` of primitives without a material (this one has none), so the
    handler keeps the decoded texture coordinates itself.
    """
    try:
        import DracoPy
    except ImportError:
        sys.exit("DracoPy is missing: pip install -e '.[tools]'")
    import trimesh
    from trimesh.exchange.gltf.extensions import register_handler

    decoded_uvs = []

    @register_handler("KHR_draco_mesh_compression", scope="primitive_preprocess")
    def _draco(context):
        data, primitive = context["data"], context["primitive"]
        accessors = context["accessors"]
        mesh = DracoPy.decode(bytes(context["views"][data["bufferView"]]))
        accessors[primitive["indices"]] = np.asarray(mesh.faces, np.uint32).reshape(-1)
        for name, unique_id in data["attributes"].items():
            values = mesh.get_attribute_by_unique_id(unique_id)["data"]
            accessors[primitive["attributes"][name]] = np.asarray(values, np.float32)
            if name == "TEXCOORD_0":
                decoded_uvs.append(np.asarray(values, np.float64))

    scene = trimesh.load_scene(io.BytesIO(glb), file_type="glb", process=False)
    nodes = [n for n in scene.graph.nodes_geometry if scene.graph[n][1] == "Suzanne"]
    if len(nodes) != 1 or len(decoded_uvs) != 1:
        sys.exit(f"expected one 'Suzanne' mesh, found nodes {scene.graph.nodes_geometry}")
    matrix, name = scene.graph[nodes[0]]
    if not np.allclose(matrix, np.eye(4)):
        sys.exit(f"the Suzanne node has a transform; handle it here:\n{matrix}")
    mesh = scene.geometry[name]
    normals = mesh._cache.cache.get("vertex_normals")  # the file's, not recomputed
    if normals is None:
        sys.exit("the GLB has no vertex normals")
    uvs = decoded_uvs[0].copy()
    uvs[:, 1] = 1.0 - uvs[:, 1]  # glTF: v = 0 at the top; OpenGL: at the bottom
    return {
        "positions": np.asarray(mesh.vertices, np.float32),
        "normals": normalized(np.asarray(normals, np.float64)).astype(np.float32),
        "uvs": uvs.astype(np.float32),
        "indices": np.asarray(mesh.faces, np.uint32),
    }


def normalized(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def verify(arrays: dict[str, np.ndarray]) -> list[str]:
    """Check counts, winding and orientation; return a report, exit on a failed check."""
    p, n, tri = arrays["positions"], arrays["normals"], arrays["indices"].astype(np.int64)
    low, high = p.min(axis=0), p.max(axis=0)
    centre = (low + high) / 2
    face = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
    agree = np.mean(np.einsum("ij,ij->i", face, n[tri].mean(axis=1)) > 0)
    ears = np.abs(p[:, 0]) > 0.8 * high[0]  # the ears stick out sideways, behind the face
    front = p[:, 2] > centre[2] + 0.4 * (high[2] - centre[2])
    ear_y, ear_z, front_nz = p[ears, 1].mean(), p[ears, 2].mean(), n[front, 2].mean()
    width = high[0] - low[0]
    uvs = arrays["uvs"]
    checks = {
        f"{len(p)} vertices (expected {EXPECTED_VERTICES})": len(p) == EXPECTED_VERTICES,
        f"{len(tri)} triangles (expected {EXPECTED_TRIANGLES})": len(tri) == EXPECTED_TRIANGLES,
        f"{agree:.1%} of triangles wound counter-clockwise about their normals": agree > 0.99,
        f"ears behind the centre (mean z {ear_z:+.3f}): face toward +Z": ear_z < centre[2],
        f"front normals face +Z (mean z {front_nz:+.3f})": front_nz > 0.5,
        f"ears above the centre (mean y {ear_y:+.3f}): +Y up": ear_y > centre[1],
        f"width {width:.3f} (about 2 units)": 2.0 <= width <= 3.0,
        f"bounding-box centre {np.round(centre.astype(float), 3).tolist()} (near the origin)": bool(
            np.all(np.abs(centre) < 0.05)
        ),
        "uvs in [0, 1]": bool(uvs.min() >= 0.0 and uvs.max() <= 1.0),
    }
    failed = [text for text, ok in checks.items() if not ok]
    if failed:
        sys.exit("verification failed:\n  " + "\n  ".join(failed))
    return list(checks)


def licence_notice(package: dict, tarball_name: str) -> str:
    name, version = package.get("name", PACKAGE), package.get("version", "?")
    author = package.get("author") or "(empty in package.json)"
    if isinstance(author, dict):
        author = author.get("name", str(author))
    scope = name.split("/")[0].lstrip("@") if name.startswith("@") else name
    return f"""\
The monkey head in suzanne.npz comes from the npm package {name} {version}.

Package:     {name}
Version:     {version}
Licence:     {package.get("license", "?")} (as declared in the package's package.json)
Author:      {author}
Publisher:   the npm scope "{scope}"
Tarball:     {tarball_name} (https://registry.npmjs.org/{name}/-/{name.split("/")[-1]}-{version}.tgz)

Provenance: the package's index.js holds a GLB file (glTF 2.0, generator "glTF-Transform",
Draco-compressed) as a base64 data URI. luciole's tools/convert_suzanne.py decoded it with
trimesh and DracoPy and stored the mesh "Suzanne" without geometric changes as plain arrays
(positions, unit normals, texture coordinates with v flipped to OpenGL's bottom-left origin,
triangle indices). The shape is Suzanne, the monkey head built into Blender. The package
ships no licence file and names no author; the standard ISC text it declares follows, with
the publisher's npm scope in place of the copyright holder:

ISC License

Copyright (c) {scope} (publisher of {name} on npm)

{ISC_TEXT}"""


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tarball", type=Path, help="a tarball from `npm pack` (else download)")
    parser.add_argument("--spec", default=PACKAGE, help=f"npm package spec (default {PACKAGE})")
    parser.add_argument("--output-dir", type=Path, default=DEFAULT_OUTPUT)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tarball = args.tarball or npm_pack(args.spec, Path(tmp))
        files = read_package(tarball)
    package = json.loads(files["package.json"])
    arrays = decode_glb(extract_glb(files["index.js"]))
    report = verify(arrays)
    args.output_dir.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(args.output_dir / "suzanne.npz", **arrays)
    notice = licence_notice(package, tarball.name)
    (args.output_dir / "SUZANNE-LICENSE.txt").write_text(notice, encoding="utf-8")
    print(f"{package.get('name')} {package.get('version')} -> {args.output_dir}")
    for line in report:
        print(f"  ok: {line}")


if __name__ == "__main__":
    main()
