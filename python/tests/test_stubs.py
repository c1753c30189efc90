"""The stubs and the module agree: every public name of hopdrone._native is in _native.pyi and
every name there exists, with the issue's names (#24) checked one by one."""

import ast
import pathlib

import hopdrone
import hopdrone._native as native

STUB = pathlib.Path(hopdrone.__file__).with_name("_native.pyi")

# The names the issue fixes, as users and the project's checks call them.
REQUIRED = {
    "Detector": ["detect"],
    "Detection": ["corners", "bits", "margin", "contrast", "pose"],
    "Pose": ["t", "R", "distance", "reproj_px", "ambiguity"],
    "Camera": ["tello", "load"],
    "Patterns": ["generate", "load", "save", "names", "__len__", "__getitem__"],
    "Recognizer": ["recognize"],
    "Sim": ["host", "status", "__enter__", "__exit__"],
    "Tello": [
        "connect", "takeoff", "land", "emergency", "end", "move_up", "move_down", "move_left",
        "move_right", "move_forward", "move_back", "rotate_clockwise", "rotate_counter_clockwise",
        "flip", "go_xyz_speed", "send_rc_control", "get_battery", "get_height", "get_distance_tof",
        "get_yaw", "get_pitch", "get_roll", "get_speed_x", "get_speed_y", "get_speed_z",
        "get_temperature", "get_current_state", "streamon", "streamoff", "get_frame_read",
        "__enter__", "__exit__",
    ],
    "FrameRead": ["frame"],
    "Mission": ["load", "default"],
    "TelloError": [],
}
FUNCTIONS = ["render_marker", "fly"]

SPECIAL = {"__init__", "__enter__", "__exit__", "__len__", "__getitem__"}


def stub_names():
    tree = ast.parse(STUB.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            names = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    names.add(item.name)
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    names.add(item.target.id)
            members[node.name] = names
        elif isinstance(node, ast.FunctionDef):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and not node.target.id.startswith("_"):
            top.add(node.target.id)
    return top, members


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_") or n in SPECIAL}


def test_every_name_is_in_the_stubs_and_exists():
    top, members = stub_names()
    runtime = {n for n in dir(native) if not n.startswith("__")} - {"_native"}
    assert runtime == top, (runtime - top, top - runtime)
    checked = 0
    for cls, names in members.items():
        obj = getattr(native, cls)
        inherited = set(dir(Exception)) if issubclass(obj, BaseException) else set()
        have = public(obj) - inherited - {"__init__"}
        names = names - {"__init__"}
        assert not names - have, f"{cls}: in the stubs, not in the module: {names - have}"
        undocumented = {n for n in have - names if not n.startswith("__")}
        assert not undocumented, f"{cls}: in the module, not in the stubs: {undocumented}"
        checked += len(names)
    assert checked > 120, checked


def test_the_issues_names():
    top, members = stub_names()
    n = 0
    for cls, names in REQUIRED.items():
        assert hasattr(hopdrone, cls) and cls in top
        for name in names:
            assert name in public(getattr(hopdrone, cls)), f"hopdrone.{cls}.{name}"
            assert name in members[cls], f"hopdrone.{cls}.{name} is not in the stubs"
            n += 1
    for f in FUNCTIONS:
        assert callable(getattr(hopdrone, f)) and f in top
        n += 1
    assert issubclass(hopdrone.TelloError, hopdrone.HopdroneError)
    assert (hopdrone.Detector.__module__, hopdrone.Tello.__module__) == ("hopdrone", "hopdrone")
    assert n == 61, n
    assert (STUB.parent / "py.typed").exists()


def test_every_name_in_the_stubs_is_documented():
    tree = ast.parse(STUB.read_text())
    missing, documented = [], 0
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            if ast.get_docstring(node):
                documented += 1
            else:
                missing.append(node.name)
        if not isinstance(node, ast.ClassDef):
            continue
        if not ast.get_docstring(node):
            missing.append(node.name)
        body = node.body
        for i, item in enumerate(body):
            if isinstance(item, ast.FunctionDef):
                ok = ast.get_docstring(item) is not None
            elif isinstance(item, ast.AnnAssign):
                nxt = body[i + 1] if i + 1 < len(body) else None
                ok = isinstance(nxt, ast.Expr) and isinstance(nxt.value, ast.Constant) and isinstance(nxt.value.value, str)
            else:
                continue
            if ok:
                documented += 1
            else:
                missing.append(f"{node.name}.{getattr(item, 'name', None) or item.target.id}")
    assert not missing, f"no docstring in the stubs: {missing}"
    assert documented > 140, documented
