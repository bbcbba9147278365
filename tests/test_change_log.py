"""The change log: one scene's changes leave other scenes' tables alone; the log's trim is
safe while another thread appends."""

from __future__ import annotations

import threading
import time

import luciole as lc
from luciole import changes
from luciole.render.scene_table import SceneTable, scene_table


def _scene(count: int = 3):
    scene = lc.Scene()
    box = lc.geometry.box(0.2, 0.2, 0.2)
    meshes = [scene.add(lc.Mesh(box, translation=(i, 0, 0))) for i in range(count)]
    scene.add(lc.DirectionalLight(direction=(0, -1, -1)))
    return scene, meshes


def _counting_rebuilds(monkeypatch) -> dict:
    counts: dict[int, int] = {}
    original = SceneTable._rebuild

    def counted(self):
        counts[id(self.scene)] = counts.get(id(self.scene), 0) + 1
        original(self)

    monkeypatch.setattr(SceneTable, "_rebuild", counted)
    return counts


def test_changing_one_scene_leaves_the_other_scenes_tables(monkeypatch):
    counts = _counting_rebuilds(monkeypatch)
    first, _ = _scene()
    second, meshes = _scene()
    scene_table(first), scene_table(second)
    assert counts == {id(first): 1, id(second): 1}
    second.add(lc.Mesh(lc.geometry.sphere(0.1)))  # another scene grows
    meshes[0].visible = False
    meshes[1].material = lc.PhongMaterial(diffuse=(1, 0, 0))
    loose = lc.Mesh(lc.geometry.box())  # in no scene at all
    loose.outline = lc.Outline(width=2)
    assert scene_table(first).version == 1 and counts[id(first)] == 1
    table = scene_table(second)
    assert counts[id(second)] == 2 and len(table.meshes) == 3  # 4 meshes, one hidden
    first.children[0].cast_shadow = False  # its own node: rebuilt
    scene_table(first)
    assert counts[id(first)] == 2


def test_a_hidden_subtree_counts_once_shown(monkeypatch):
    counts = _counting_rebuilds(monkeypatch)
    scene, _ = _scene()
    group = scene.add(lc.Node(visible=False))
    inner = group.add(lc.Mesh(lc.geometry.box()))
    assert len(scene_table(scene).meshes) == 3
    inner.material = lc.PhongMaterial(diffuse=0.5)  # not drawn: nothing to rebuild
    scene_table(scene)
    assert counts[id(scene)] == 1
    group.visible = True
    assert len(scene_table(scene).meshes) == 4


def test_reading_the_log_while_another_thread_appends_and_trims(monkeypatch):
    monkeypatch.setattr(changes, "LOG_LIMIT", 64)
    log = changes.NodeLog()
    total = 20_000

    def writer():
        for value in range(total):
            log.append(value)  # entry i of the log holds i
            if value % 16 == 0:
                time.sleep(0)  # let the reader run between appends

    thread = threading.Thread(target=writer)
    thread.start()
    position, reads, resets = 0, 0, 0
    while thread.is_alive() or position < total:
        nodes, end = log.since(position)
        if nodes is None:  # fell behind the trim: a planner rebuilds, then goes on
            resets += 1
        else:
            assert nodes == list(range(position, position + len(nodes)))
            assert end == position + len(nodes)
            reads += len(nodes)
        position = end
        if not thread.is_alive() and position >= total:
            break
    thread.join()
    assert position == total and log.position == total
    assert reads > 0 and len(log.nodes) <= 64


def test_a_dynamic_system_growing_rebuilds_its_own_scene_only(monkeypatch):
    from luciole.dynamics import DynamicSystem

    counts = _counting_rebuilds(monkeypatch)
    first, _ = _scene()
    second, _ = _scene()
    system = second.add(DynamicSystem())
    scene_table(first), scene_table(second)
    assert counts == {id(first): 1, id(second): 1}
    system.add_particles([(0, 1, 0), (1, 1, 0)], radii=0.2)
    assert scene_table(first).version == 1 and counts[id(first)] == 1
    table = scene_table(second)
    assert counts[id(second)] == 2 and system.spheres in table.meshes
