"""OMPL.app problems (.cfg + COLLADA) from Python: Scene.load reads them, cfree.plan solves
them, bad keys are ValueErrors naming the key. The .dae files are written here from string
templates (OMPL.app's own files may not be redistributed). Cost: well under a second."""

import numpy as np
import pytest

import cfree


def box_geometry(gid, lo, hi):
    """A box as one <geometry> of 12 <triangles>."""
    v = [[lo[0] if i & 1 == 0 else hi[0], lo[1] if i & 2 == 0 else hi[1], lo[2] if i & 4 == 0 else hi[2]] for i in range(8)]
    quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    tris = [i for q in quads for i in (q[0], q[1], q[2], q[0], q[2], q[3])]
    pos = " ".join(str(x) for p in v for x in p)
    return (
        f'<geometry id="{gid}"><mesh><source id="{gid}-p"><float_array id="{gid}-a" count="24">{pos}</float_array>'
        f'<technique_common><accessor source="#{gid}-a" count="8" stride="3"/></technique_common></source>'
        f'<vertices id="{gid}-v"><input semantic="POSITION" source="#{gid}-p"/></vertices>'
        f'<triangles count="12"><input semantic="VERTEX" source="#{gid}-v" offset="0"/>'
        f'<p>{" ".join(map(str, tris))}</p></triangles></mesh></geometry>'
    )


def document(geometries, nodes, up="Y_UP", meter=1.0):
    return (
        '<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">'
        f'<asset><unit meter="{meter}"/><up_axis>{up}</up_axis></asset>'
        f"<library_geometries>{geometries}</library_geometries>"
        f'<library_visual_scenes><visual_scene id="s">{nodes}</visual_scene></library_visual_scenes>'
        '<scene><instance_visual_scene url="#s"/></scene></COLLADA>'
    )


def write_window_problem(d):
    """A wall x in [4, 5] across [0, 10]^3 with a window y, z in [4, 6] (four geometries in
    a Z_UP file: file (x, y, z) is world (x, z, -y)); a unit cube robot written off its
    centre inside a translated node."""
    walls = [([4, 0, 0], [5, 4, 10]), ([4, 6, 0], [5, 10, 10]), ([4, 4, 0], [5, 6, 4]), ([4, 4, 6], [5, 6, 10])]
    geoms, nodes = "", ""
    for i, (lo, hi) in enumerate(walls):
        # World (X, Y, Z) -> file (X, -Z, Y).
        flo = [lo[0], -hi[2], lo[1]]
        fhi = [hi[0], -lo[2], hi[1]]
        geoms += box_geometry(f"w{i}", flo, fhi)
        nodes += f'<node><instance_geometry url="#w{i}"/></node>'
    (d / "env.dae").write_text(document(geoms, nodes, up="Z_UP"))
    cube = box_geometry("c", [-0.5] * 3, [0.5] * 3)
    (d / "robot.dae").write_text(document(cube, '<node><translate>20 20 20</translate><instance_geometry url="#c"/></node>'))
    cfg = """# cfree's test problem
[problem]
name = window
robot = robot.dae
world = env.dae
start.x = 2
start.y = 5
start.z = 5
start.theta = 0
start.axis.x = 1
start.axis.y = 0
start.axis.z = 0
goal.x = 8
goal.y = 5
goal.z = 5
goal.theta = 0
goal.axis.x = 1
goal.axis.y = 0
goal.axis.z = 0
volume.min.x = 0
volume.min.y = 0
volume.min.z = 0
volume.max.x = 10
volume.max.y = 10
volume.max.z = 10
[benchmark]
time_limit = 10
run_count = 5
[planner]
rrtconnect=
"""
    (d / "window.cfg").write_text(cfg)
    return d / "window.cfg"


def test_a_cfg_loads_and_plans_from_python(tmp_path):
    scene = cfree.Scene.load(write_window_problem(tmp_path))
    assert scene.name == "window" and scene.space.dim == 7
    info = scene.omplapp
    assert np.allclose(info["robot_center"], [20, 20, 20])
    assert info["planners"] == ["rrtconnect"] and info["run_count"] == 5
    assert scene.planner["time_limit"] == 10.0
    assert scene.is_valid([4.5, 5, 5, 0, 0, 0, 1]) and not scene.is_valid([4.5, 2, 5, 0, 0, 0, 1])
    r = cfree.plan(scene, seed=4)
    assert r.solved
    assert np.allclose(r.path[0], scene.start) and np.allclose(r.path[-1], scene.goal)
    assert scene.is_valid(r.path).all()


def test_toml_scenes_have_no_omplapp_extras():
    import pathlib

    scene = cfree.Scene.load(pathlib.Path(__file__).resolve().parents[2] / "scenes" / "narrow_passage.toml")
    assert scene.omplapp is None


def test_bad_cfg_keys_and_missing_meshes_are_value_errors_naming_them(tmp_path):
    good = write_window_problem(tmp_path).read_text()
    for text, want in [
        (good.replace("[problem]\n", "[problem]\ncontrol = blimp\n"), "problem.control"),
        (good.replace("robot = robot.dae", "robot = gone.dae"), "gone.dae"),
        (good.replace("[benchmark]\n", "[benchmark]\nturbo = 1\n"), "benchmark.turbo"),
    ]:
        p = tmp_path / "bad.cfg"
        p.write_text(text)
        with pytest.raises(ValueError, match=want):
            cfree.Scene.load(p)


def test_a_cfg_is_a_benchmark_for_cfree_bench_run(tmp_path, capsys):
    """``cfree.bench.run("problem.cfg")`` runs it as ``ompl_benchmark`` does: ``run_count``
    seeds for each ``[planner]`` instance, planners cfree lacks skipped with a note."""
    from cfree import bench

    cfg = write_window_problem(tmp_path)
    text = cfg.read_text().replace("run_count = 5", "run_count = 2").replace("rrtconnect=", "rrtconnect=\nsbl=\nrrt=")
    cfg.write_text(text)
    db = tmp_path / "window.db"
    stats = bench.run(str(cfg), str(db), progress=False)
    assert (stats["ran"], stats["errors"]) == (4, 0)
    assert "skipped planners cfree does not have: sbl" in capsys.readouterr().err
    rows = bench.runs(str(db))
    assert sorted({r["planner"] for r in rows}) == ["RRT", "RRTConnect"]
    assert sorted(r["seed"] for r in rows) == [0, 0, 1, 1]
