#!/usr/bin/env python3
"""Every refused input: exit status 2, one line on standard error beginning `scm: error:` that
names the file, the field and the value (each case lists what the line must hold), and no
summary.json. A table of cases by category, built from three valid scenes (press, wheel rig,
bevameter) by changing one thing at a time, plus meshes, DEMs, command lines and output folders.

  python3 tests/cli/bad_inputs.py SCM_BINARY WORK_DIR [--list] [--only NAME_PART]

Prints one line per case and a count per category; exits 1 if any case fails.
"""
import copy
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import zlib

SOIL = {"n": 0.63, "kc": 2370, "kphi": 63000, "c": 880, "phi": 24.8}
PROBE = {"type": "probe", "diameter": 0.15}
PRESS = {"scenario": "press", "soil": SOIL,
         "terrain": {"spacing": 0.01, "size": [1, 1], "origin": [-0.5, -0.5]},
         "dt": 0.01, "steps": 3,
         "options": {"footprint": "subcell", "erosion": True},
         "outputs": {"png": False, "vdb": False},
         "bodies": [{"name": "b", "mesh": PROBE, "position": [0, 0, 0.0], "velocity": [0, 0, -0.5]}]}
RIG = {"scenario": "wheel_rig", "soil": SOIL,
       "terrain": {"spacing": 0.01, "size": [1, 0.4], "origin": [-0.3, -0.2]},
       "dt": 0.01, "duration": 0.05, "outputs": {"png": False, "vdb": False},
       "rig": {"mass": 10, "radius": 0.15, "width": 0.1, "speed": 0.1, "slip": 0.2},
       "bodies": [{"name": "wheel", "mesh": {"type": "wheel", "radius": 0.15, "width": 0.1},
                   "position": [0, 0, 0.15]}]}
RIG_FILE_MESH = copy.deepcopy(RIG)  # a mesh that is no generated wheel: radius and width needed in the rig
RIG_FILE_MESH["bodies"][0]["mesh"] = {"type": "plate", "size": [0.3, 0.1], "height": 0.3}
BEV = {"scenario": "bevameter", "soil": SOIL,
       "bevameter": {"diameters": [0.15, 0.3], "resolutions": [0.01], "methods": ["rays"], "probes": ["fine"],
                     "max_sinkage": 0.01}}

cases = []  # (category, name, files {name: bytes or dict}, argv after "run" with {w} = case folder, substrings)


def case(category, name, scene=None, subs=(), files=None, argv=None):
    f = dict(files or {})
    if scene is not None:
        f["scene.json"] = scene
    cases.append((category, name, f, argv or ["{w}/scene.json", "--out", "{w}/out", "--no-plot"], list(subs)))


def with_(base, path, value):
    """A copy of base with the dotted path (list indices as numbers) set; value DELETE removes it."""
    s = copy.deepcopy(base)
    keys = [int(k) if k.isdigit() else k for k in path.split(".")]
    node = s
    for k in keys[:-1]:
        node = node[k]
    if value is DELETE:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return s


DELETE = object()


def get(base, path):
    """The value at the dotted path (list indices as numbers)."""
    node = base
    for k in path.split("."):
        node = node[int(k) if k.isdigit() else k]
    return node


def png16(w, h, depth=16, colour=0, rows=None, truncate=None):
    """A greyscale PNG of w x h pixels (all mid-grey), optionally cut short."""
    px = (b"\x80\x00" if depth == 16 else b"\x80") * w
    raw = b"".join(b"\x00" + px for _ in range(h if rows is None else rows))

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)

    data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    return data[:truncate] if truncate else data


def esri(ncols=3, nrows=3, cell="0.5", values=None, extra=""):
    vals = values if values is not None else " ".join(["0.1"] * (ncols * nrows))
    return (f"ncols {ncols}\nnrows {nrows}\nxllcorner -1\nyllcorner -1\ncellsize {cell}\n{extra}{vals}\n").encode()


def build():
    # --- JSON syntax -------------------------------------------------------------------------
    for name, text, sub in [
            ("truncated", b'{"scenario": "press", "soil": ', "malformed JSON"),
            ("trailing_comma", b'{"scenario": "press",}', "malformed JSON"),
            ("bare_nan", b'{"scenario": "press", "dt": NaN}', "malformed JSON"),
            ("single_quotes", b"{'scenario': 'press'}", "malformed JSON"),
            ("empty_file", b"", "malformed JSON"),
            ("binary_garbage", bytes(range(256)), "malformed JSON"),
            ("unterminated_string", b'{"scenario": "press', "malformed JSON"),
            ("number_overflow", json.dumps(PRESS).replace('"dt": 0.01', '"dt": 1e999').encode(), "'dt'"),
            ("negative_overflow", json.dumps(PRESS).replace('"steps": 3', '"steps": -1e999').encode(), "'steps'"),
            ("top_level_array", b"[1, 2]", "JSON object"),
            ("top_level_number", b"3", "JSON object"),
            ("top_level_string", b'"press"', "JSON object"),
            ("nul_inside", b'{"scenario": "pr\x00ess"}', "malformed JSON")]:
        case("json syntax", name, files={"scene.json": text}, subs=["scene.json", sub])
    # --- duplicate keys ------------------------------------------------------------------------
    for name, old, new, field in [
            ("root", '"dt": 0.01', '"dt": 0.01, "dt": 0.02', "'dt'"),
            ("terrain", '"spacing": 0.01', '"spacing": 0.01, "spacing": 0.02', "'terrain.spacing'"),
            ("options", '"erosion": true', '"erosion": true, "erosion": false', "'options.erosion'"),
            ("body", '"name": "b"', '"name": "b", "name": "c"', "'bodies[0].name'"),
            ("mesh", '"diameter": 0.15', '"diameter": 0.15, "diameter": 0.2', "'bodies[0].mesh.diameter'"),
            ("soil", '"kc": 2370', '"kc": 2370, "kc": 1', "'soil.kc'")]:
        text = json.dumps(PRESS).replace(old, new)
        assert text != json.dumps(PRESS), name
        case("duplicate keys", name, files={"scene.json": text.encode()}, subs=[field, "twice"])
    # --- unknown keys (typos, with the nearest known name) ---------------------------------------
    for name, base, path, value, near in [
            ("root_optoins", PRESS, "optoins", {"erosion": False}, "options"),
            ("root_stpes", PRESS, "stpes", 3, "steps"),
            ("options_bananas", PRESS, "options.bananas", 1, None),
            ("options_erosoin", PRESS, "options.erosoin", False, "erosion"),
            ("options_footprnt", PRESS, "options.footprnt", "rays", "footprint"),
            ("terrain_spaceing", PRESS, "terrain.spaceing", 0.01, "spacing"),
            ("terrain_orign", PRESS, "terrain.orign", [0, 0], "origin"),
            ("body_velocty", PRESS, "bodies.0.velocty", [0, 0, -1], "velocity"),
            ("body_positon", PRESS, "bodies.0.positon", [0, 0, 0], "position"),
            ("mesh_diametre", PRESS, "bodies.0.mesh.diametre", 0.1, "diameter"),
            ("soil_kphi_typo", PRESS, "soil.kpih", 1, "kphi"),
            ("outputs_pgn", PRESS, "outputs.pgn", False, "png"),
            ("rig_mas", RIG, "rig.mas", 10, "mass"),
            ("rig_slipp", RIG, "rig.slipp", 0.3, "slip"),
            ("rig_in_press", PRESS, "rig", {"mass": 1}, None),
            ("bevameter_diameter", BEV, "bevameter.diameter", [0.1], "diameters"),
            ("bevameter_terrain", BEV, "terrain", {"spacing": 0.01}, None)]:
        case("unknown keys", name, with_(base, path, value),
             ["'" + path.replace(".0.", "[0].") + "'", "unknown field"] + (["did you mean '%s'" % near] if near else []))
    case("unknown keys", "motion_spede", with_(PRESS, "bodies.0.motion", {"type": "wheel", "radius": 0.1, "speed": 0.1,
                                                                         "slip": 0.1, "spede": 1}),
         ["'bodies[0].motion.spede'", "did you mean 'speed'"])
    # --- missing fields ----------------------------------------------------------------------
    for base, path in [(PRESS, "scenario"), (PRESS, "soil"), (PRESS, "terrain"), (PRESS, "dt"), (PRESS, "bodies"),
                       (PRESS, "terrain.spacing"), (PRESS, "terrain.size"), (PRESS, "bodies.0.mesh"),
                       (PRESS, "bodies.0.mesh.type"), (PRESS, "bodies.0.mesh.diameter"), (PRESS, "soil.n"),
                       (PRESS, "soil.kc"), (PRESS, "soil.kphi"), (PRESS, "soil.c"), (PRESS, "soil.phi"),
                       (RIG, "rig"), (RIG, "rig.mass"), (RIG_FILE_MESH, "rig.radius"), (RIG_FILE_MESH, "rig.width"), (RIG, "rig.speed"),
                       (RIG, "bodies.0.mesh.radius"), (BEV, "bevameter"), (BEV, "bevameter.diameters"),
                       (BEV, "bevameter.methods")]:
        case("missing fields", base["scenario"] + "_" + path.replace(".0.", "_").replace(".", "_"),
             with_(base, path, DELETE), ["'" + path.replace(".0.", "[0].").replace(".0", "") + "'"])
    # --- wrong types -------------------------------------------------------------------------
    for base, path in [(PRESS, "dt"), (PRESS, "steps"), (PRESS, "terrain.spacing"), (PRESS, "terrain.size"),
                       (PRESS, "terrain"), (PRESS, "bodies"), (PRESS, "bodies.0.mesh"), (PRESS, "bodies.0.position"),
                       (PRESS, "bodies.0.velocity"), (PRESS, "options.footprint"), (PRESS, "options.erosion"),
                       (PRESS, "soil.n"), (PRESS, "bodies.0.mesh.diameter"), (RIG, "rig.mass"), (RIG, "rig.slip"),
                       (BEV, "bevameter.diameters")]:
        for tname, v in [("string", "0.1"), ("object", {"x": 1}), ("bool", True), ("null", None), ("list", [1, 2])]:
            orig = get(base, path)
            if type(orig) is type(v) or (isinstance(orig, list) and tname == "list") or \
                    (isinstance(orig, bool) and tname == "bool"):
                continue
            if path == "bodies" and tname == "list":
                continue
            case("wrong types", base["scenario"] + "_" + path.replace(".0.", "_").replace(".", "_") + "_" + tname,
                 with_(base, path, v), ["'" + path.replace(".0.", "[0].") + "'"])
    # --- numeric ranges ----------------------------------------------------------------------
    for base, path, values in [
            (PRESS, "dt", [0, -0.01]), (PRESS, "steps", [0, -5, 1e12, 2.5]),
            (PRESS, "terrain.spacing", [0, -0.01]), (PRESS, "terrain.size.0", [0, -1, 1e300]),
            (PRESS, "bodies.0.mesh.diameter", [0, -0.1, 1e6]), (PRESS, "bodies.0.position.2", [1e300, -1e6]),
            (PRESS, "options.erosion_max_iterations", [-1, 1e12]), (PRESS, "options.erosion_tolerance", [0, -1]),
            (PRESS, "options.erosion_margin", [-0.1]), (PRESS, "options.erosion_tile", [3, 0, 1000]),
            (PRESS, "options.deposition_exponent", [2, 0, 9]), (PRESS, "options.subcell_samples", [0, 100]),
            (PRESS, "options.subcell_sagitta", [0, -1e-3, 1e-7, 0.5]),
            (PRESS, "bodies.0.mu", [-0.5]), (PRESS, "bodies.0.v_eps", [0, -1]),
            (RIG, "rig.mass", [0, -10]), (RIG, "rig.radius", [0, -0.1]), (RIG, "rig.speed", [0, -0.1]),
            (RIG, "rig.slip", [1.0, -1.5, 7]), (RIG, "rig.zeta", [-1]), (RIG, "rig.ramp_time", [0, -1]),
            (RIG, "rig.steady_from", [10, -1]), (RIG, "rig.gravity", [0, -9.81]),
            (RIG, "rig.slip_angle", [1.6, -2, 90]),
            (RIG, "bodies.0.mesh.segments", [2, 0, 1 << 21]), (RIG, "bodies.0.mesh.width_segments", [0, 1 << 17]),
            (BEV, "bevameter.max_sinkage", [0, -0.1, 1e6]), (BEV, "bevameter.sinkage_step", [0, 1]),
            (BEV, "bevameter.diameters.0", [0, -0.15]), (BEV, "bevameter.resolutions.0", [0, 1e-5])]:
        for v in values:
            p = path
            label = re.sub(r"\[\d+\]$", "", re.sub(r"\.(\d+)", r"[\1]", p))  # the field, any index after it
            case("numeric ranges", base["scenario"] + "_" + p.replace(".", "_") + "_" + str(v), with_(base, p, v),
                 ["'" + label])
    case("numeric ranges", "rig_slip_angles_out_of_range", with_(RIG, "rig.slip_angles", [0, 1.6]),
         ["'rig.slip_angles[1]'", "1.6", "radians"])
    case("numeric ranges", "rig_slip_angles_two_slips",
         with_(with_(with_(RIG, "rig.slip", DELETE), "rig.slips", [0.1, 0.2]), "rig.slip_angles", [0, 0.1]),
         ["'rig.slips'", "one slip"])
    case("numeric ranges", "press_dt_1e308", with_(PRESS, "dt", 1e308), ["body 'b' at t = 0 s", "21 m range"])
    case("numeric ranges", "press_spacing_1e-9", with_(PRESS, "terrain.spacing", 1e-9),
         ["'bodies[0].mesh.diameter'", "meshed every 1e-09 m, the terrain spacing"])
    case("numeric ranges", "press_outputs_steady_from_late", with_(PRESS, "outputs.steady_from", 5.0),
         ["'outputs.steady_from'", "before the run ends"])
    case("numeric ranges", "press_spacing_1e-12", with_(PRESS, "terrain.spacing", 1e-12), ["'terrain.size[0]'", "2^30"])
    case("numeric ranges", "press_velocity_huge", with_(PRESS, "bodies.0.velocity", [0, 0, -1e9]),
         ["'bodies[0].velocity[2]'", "m/s"])
    case("numeric ranges", "press_angular_velocity_huge", with_(PRESS, "bodies.0.angular_velocity", [0, 1e300, 0]),
         ["'bodies[0].angular_velocity[1]'"])
    case("numeric ranges", "press_dt_huge_mid_run", with_(PRESS, "dt", 20), ["body 'b' at t =", "21 m range"])
    case("numeric ranges", "press_duration_1e9_steps", with_(with_(PRESS, "steps", DELETE), "duration", 1e7),
         ["'duration'"])
    case("numeric ranges", "press_steps_long", with_(with_(PRESS, "dt", 1e-7), "steps", 100000000),
         ["'steps'", "--force"])
    # --- soil parameters ---------------------------------------------------------------------
    for key, values in [("n", [0, -1, 4]), ("kc", [-1e9, -1e7, 1e300]), ("kphi", [0, -1, 1e300]),
                        ("c", [-1, 1e12]), ("phi", [90, -5, 120]), ("repose", [95, -1]), ("b_min", [0, -0.02, 5]),
                        ("K", [0, -0.01, 10]), ("reload_k0", [-1]), ("reload_au", [-1e9]),
                        ("unit_weight", [-1, 1e5])]:
        for v in values:
            case("soil parameters", "%s_%g" % (key, v), with_(PRESS, "soil." + key, v), ["'soil." + key + "'"])
    soil_file = dict(SOIL, kphi=-1)
    case("soil parameters", "file_bad_kphi", with_(PRESS, "soil", "soil.json"), ["soil.json", "'kphi'"],
         files={"soil.json": soil_file})
    case("soil parameters", "file_unknown_key", with_(PRESS, "soil", "soil.json"), ["soil.json", "'kpih'", "kphi"],
         files={"soil.json": dict(SOIL, kpih=1)})
    case("soil parameters", "file_missing", with_(PRESS, "soil", "nope.json"), ["nope.json", "cannot open"])
    case("soil parameters", "file_is_directory", with_(PRESS, "soil", "."), ["directory"])
    case("soil parameters", "file_malformed", with_(PRESS, "soil", "soil.json"), ["soil.json", "malformed"],
         files={"soil.json": b'{"n": 0.6,'})
    # --- sidewall bulldozing: Hegedus' law needs the soil's unit weight ------------------------
    SIDE = with_(RIG, "options", {"sidewall_bulldozing": True})
    case("sidewall bulldozing", "no_unit_weight", SIDE, ["'options.sidewall_bulldozing'", "unit_weight"])
    case("sidewall bulldozing", "no_unit_weight_in_file", with_(SIDE, "soil", "soil.json"),
         ["'options.sidewall_bulldozing'", "unit_weight", "soil.json"], files={"soil.json": SOIL})
    case("sidewall bulldozing", "not_boolean", with_(SIDE, "options.sidewall_bulldozing", "yes"),
         ["'options.sidewall_bulldozing'"])
    case("sidewall bulldozing", "unit_weight_nan", with_(SIDE, "soil.unit_weight", "NaN"), ["'soil.unit_weight'"])
    # --- the MuJoCo rover ----------------------------------------------------------------------
    ROVER = with_(with_(with_(RIG, "scenario", "mujoco_rover"), "rig.wheels",
                        [[0.35, -0.3], [0, -0.3], [-0.35, -0.3], [0.35, 0.3], [0, 0.3], [-0.35, 0.3]]),
                  "terrain", {"spacing": 0.01, "size": [1.6, 1.0], "origin": [-0.8, -0.5025]})
    ROVER = with_(with_(ROVER, "rig.mass", 100), "mujoco", {"drive": "tethered"})
    case("mujoco rover", "five_wheels", with_(ROVER, "rig.wheels", ROVER["rig"]["wheels"][:5]),
         ["'rig.wheels'", "5 wheels", "three a side"])
    case("mujoco rover", "four_on_one_side", with_(ROVER, "rig.wheels.5", [-0.35, -0.1]),
         ["'rig.wheels'", "4 with y < 0", "three a side"])
    case("mujoco rover", "axles_together", with_(ROVER, "rig.wheels.1", [0.34, -0.3]),
         ["'rig.wheels'", "apart along x"])
    case("mujoco rover", "rig_spin", with_(ROVER, "rig.spin", "towed"), ["'rig.spin'", "speed-driven"])
    case("mujoco rover", "rig_slip_angle", with_(ROVER, "rig.slip_angle", 0.1), ["'rig.slip_angle'", "speed-driven"])
    case("mujoco rover", "drive_unknown", with_(ROVER, "mujoco.drive", "crawl"), ["'mujoco.drive'", "crawl"])
    case("mujoco rover", "turn_when_tethered", with_(ROVER, "mujoco.turn_radius", 2.0),
         ["'mujoco.turn_radius'", "tethered", "free"])
    case("mujoco rover", "turn_radius_inside", with_(with_(ROVER, "mujoco.drive", "free"), "mujoco.turn_radius", 0.3),
         ["'mujoco.turn_radius'", "0.3", "half track"])
    case("mujoco rover", "turn_radius_nan", with_(with_(ROVER, "mujoco.drive", "free"), "mujoco.turn_radius", "nan"),
         ["'mujoco.turn_radius'"])
    case("mujoco rover", "links_too_heavy", with_(ROVER, "mujoco.wheel_mass", 16),
         ["'mujoco.wheel_mass'", "16", "chassis"])
    case("mujoco rover", "mass_negative", with_(ROVER, "mujoco.bogie_mass", -1), ["'mujoco.bogie_mass'", "-1"])
    case("mujoco rover", "load_offset_far", with_(ROVER, "mujoco.load_offset", 0.5), ["'mujoco.load_offset'", "0.5"])
    case("mujoco rover", "chassis_height_negative", with_(ROVER, "mujoco.chassis_height", -0.1),
         ["'mujoco.chassis_height'", "-0.1"])
    case("mujoco rover", "tethered_start_y", with_(ROVER, "mujoco.start_y", 0.2), ["'mujoco.start_y'", "tethered"])
    case("mujoco rover", "unknown_key", with_(ROVER, "mujoco.drvie", "free"), ["'mujoco.drvie'", "drive"])
    case("mujoco rover", "block_on_a_rig", with_(RIG, "mujoco", {"drive": "free"}), ["'mujoco'"])
    case("mujoco rover", "wheel_leaves_terrain", with_(with_(ROVER, "rig.speed", 5.0), "duration", 0.2),
         ["wheel_", "left the terrain", "enlarge it"])
    # --- soil maps ---------------------------------------------------------------------------
    SOILMAP = with_(RIG, "soil_map", {"soils": {"b": dict(SOIL)},
                                      "regions": [{"soil": "b", "polygon": [[0, -1], [1, -1], [1, 1]]}]})
    case("soil maps", "unknown_region_soil", with_(SOILMAP, "soil_map.regions.0.soil", "c"),
         ["'soil_map.regions[0].soil'", '"c"', "no such soil"])
    case("soil maps", "polygon_two_vertices", with_(SOILMAP, "soil_map.regions.0.polygon", [[0, 0], [1, 0]]),
         ["'soil_map.regions[0].polygon'", "at least 3"])
    case("soil maps", "polygon_vertex_nan", with_(SOILMAP, "soil_map.regions.0.polygon.1", [1, "nan"]),
         ["'soil_map.regions[0].polygon[1]'", "[x, y]"])
    case("soil maps", "polygon_vertex_huge", with_(SOILMAP, "soil_map.regions.0.polygon.1", [1e300, 0]),
         ["'soil_map.regions[0].polygon[1]'", "1e7 m"])
    case("soil maps", "mapped_soil_bad_n", with_(SOILMAP, "soil_map.soils.b.n", 5),
         ["'soil_map.soils.b.n'", "5"])
    case("soil maps", "mapped_soil_file_missing", with_(SOILMAP, "soil_map.soils.b", "nope.json"),
         ["nope.json", "cannot open"])
    case("soil maps", "no_soils", with_(SOILMAP, "soil_map.soils", {}), ["'soil_map.soils'", "at least one"])
    case("soil maps", "layer_over_unknown",
         with_(SOILMAP, "soil_map.soils.b", {"soil": dict(SOIL), "thickness": 0.01, "over": "x"}),
         ["'soil_map.soils.b.over'", '"x"'])
    case("soil maps", "layer_thickness_negative",
         with_(SOILMAP, "soil_map.soils.b", {"soil": dict(SOIL), "thickness": -0.01, "over": "default"}),
         ["'soil_map.soils.b.thickness'", "-0.01"])
    case("soil maps", "layer_loop",
         with_(with_(SOILMAP, "soil_map.soils.b", {"soil": dict(SOIL), "thickness": 0.01, "over": "c"}),
               "soil_map.soils.c", {"soil": dict(SOIL), "thickness": 0.01, "over": "b"}),
         ["'soil_map.soils.", "loop"])
    case("soil maps", "unknown_key", with_(SOILMAP, "soil_map.region", []), ["'soil_map.region'", "regions"])
    RASTER = with_(SOILMAP, "soil_map.raster", {"file": "labels.asc", "labels": {"0": "default", "1": "b"}})
    case("soil maps", "raster_missing", RASTER, ["labels.asc", "not found"])
    case("soil maps", "raster_unlisted_label", RASTER, ["labels.asc", "'row 1 col 2'", "7", "not listed"],
         files={"labels.asc": esri(values="0 7 1 0 0 1 1 1 0")})
    case("soil maps", "raster_fractional_label", RASTER, ["labels.asc", "'row 3 col 3'", "0.5", "integer"],
         files={"labels.asc": esri(values="0 1 1 0 0 1 1 1 0.5")})
    case("soil maps", "raster_label_not_integer", with_(RASTER, "soil_map.raster.labels", {"one": "b"}),
         ["'soil_map.raster.labels.one'", "integer"], files={"labels.asc": esri(values="0 1 1 0 0 1 1 1 0")})
    # --- meshes ------------------------------------------------------------------------------
    def mesh(name, filename, content, subs, extra=None):
        m = {"type": "file", "path": filename}
        m.update(extra or {})
        case("meshes", name, with_(PRESS, "bodies.0.mesh", m), subs, files={filename: content} if content is not None else None)
    tri = b"v 0 0 0\nv 0.2 0 0\nv 0 0.2 0\n"
    mesh("obj_empty", "m.obj", b"# nothing\n", ["m.obj"])
    mesh("obj_degenerate", "m.obj", b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", ["m.obj", "degenerate"])
    mesh("obj_nan_vertex", "m.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", ["m.obj"])
    mesh("obj_inf_vertex", "m.obj", b"v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", ["m.obj"])
    mesh("obj_index_past_end", "m.obj", tri + b"f 1 2 9\n", ["m.obj"])
    mesh("obj_index_zero", "m.obj", tri + b"f 0 1 2\n", ["m.obj"])
    mesh("obj_garbage", "m.obj", bytes(range(256)) * 4, ["m.obj"])
    ply = (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
           b"element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n0.2 0 0\n0 0.2 0\n")
    for name, face in [("negative", b"3 0 -1 2\n"), ("minus_two", b"3 0 -2 2\n"), ("65536", b"3 0 65536 2\n"),
                       ("int_max", b"3 0 2147483647 2\n"), ("one_past", b"3 0 3 2\n"), ("declares_255", b"255 0 1 2\n"),
                       ("declares_2", b"2 0 1 2\n"), ("missing_face", b"")]:
        mesh("ply_" + name, "m.ply", ply + face, ["m.ply"])
    mesh("ply_bad_vertex_line", "m.ply", ply.replace(b"0.2 0 0\n", b"0.2 0\n") + b"3 0 1 2\n", ["m.ply", "line"])
    mesh("ply_no_end_header", "m.ply", b"ply\nformat ascii 1.0\nelement vertex 3\n", ["m.ply"])
    # found by fuzz_mesh: assimp looped forever on this header (tests/fuzz/regressions/mesh)
    mesh("ply_bad_header_line", "m.ply", ply.replace(b"ply\n", b"ply\xd4\n").replace(b"property float y", b"property floa]t y"),
         ["m.ply", "line 1"])
    mesh("ply_unknown_header_line", "m.ply", ply.replace(b"end_header", b"el floa]t y\nend_header"),
         ["m.ply", "unknown header line"])
    # found by fuzz_mesh: a PLY named .glb sent assimp guessing among all its loaders, one of
    # which hung (tests/fuzz/regressions/mesh/ply-named-glb.bin)
    for ext in ("glb", "gltf"):
        mesh("ply_named_" + ext, "m." + ext, ply + b"3 0 1 2\n", ["m." + ext, "not a " + ext])
    stl = b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.2 0 0\nvertex 0 0.2 0\nendloop\nendfacet\nendsolid x\n"
    mesh("stl_truncated_ascii", "m.stl", stl[:60], ["m.stl"])
    mesh("stl_truncated_binary", "m.stl", b"\0" * 80 + struct.pack("<I", 1000) + b"\0" * 30, ["m.stl"])
    mesh("stl_nan", "m.stl", stl.replace(b"vertex 0.2 0 0", b"vertex nan 0 0"), ["m.stl"])
    mesh("stl_nul_bytes", "m.stl", stl.replace(b"vertex 0.2 0 0", b"vertex 0.2 \0\0 0"), ["m.stl"])
    mesh("gltf_garbage", "m.gltf", b'{"asset": {"version": "2.0"}, "meshes": 7}', ["m.gltf"])
    mesh("gltf_bad_data_uri", "m.gltf", json.dumps({
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,@@@not-base64@@@"}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}]}).encode(), ["m.gltf"])
    mesh("unsupported_ext", "m.3ds", tri, ["m.3ds", "unsupported"])
    mesh("stl_300_mb", "m.stl", ("sparse", 300 * 1000 * 1000), ["'bodies[0].mesh.path'", "300 MB", "--force"])
    mesh("missing_file", "gone.obj", None, ["gone.obj", "not found"])
    mesh("directory", "sub", None, ["sub", "not a regular file"])
    mesh("empty_path", "", None, ["'bodies[0].mesh.path'", "names no mesh"])
    mesh("scale_zero", "m.obj", tri + b"f 1 2 3\n", ["'bodies[0].mesh.scale'"], {"scale": 0})
    mesh("scale_negative", "m.obj", tri + b"f 1 2 3\n", ["'bodies[0].mesh.scale'"], {"scale": -1})
    mesh("up_axis", "m.obj", tri + b"f 1 2 3\n", ["up_axis", "w"], {"up_axis": "w"})
    mesh("type_unknown", "m.obj", None, ["'bodies[0].mesh.type'", "banana"], {"type": "banana"})
    case("meshes", "probe_rim_too_many", with_(PRESS, "bodies.0.mesh.rim_segments", 1 << 21), ["rim_segments"])
    case("meshes", "plate_10km", with_(PRESS, "bodies.0.mesh", {"type": "plate", "size": [10000, 10000]}),
         ["'bodies[0].mesh.size'", "2e7 triangles"])
    case("meshes", "wheel_2e20_segments", with_(with_(RIG, "bodies.0.mesh.segments", 1 << 20),
                                                 "bodies.0.mesh.width_segments", 1 << 16), ["'bodies[0].mesh.segments'"])
    case("meshes", "probe_ring_spacing", with_(PRESS, "bodies.0.mesh.spacing", 1e-6), ["'bodies[0].mesh.spacing'"])
    case("meshes", "grouser_missing_height", with_(RIG, "bodies.0.mesh", {"type": "grouser_wheel", "radius": 0.15,
                                                                         "width": 0.1, "grousers": 12,
                                                                         "grouser_thickness": 0.02}),
         ["'bodies[0].mesh.grouser_height'"])
    # --- DEMs --------------------------------------------------------------------------------
    def dem(name, base, content, subs, filename="d.asc"):
        t = with_(PRESS, "terrain.base", base)
        case("dems", name, t, subs, files={filename: content} if content is not None else None)
    asc = {"type": "esri_ascii", "file": "d.asc"}
    dem("esri_missing", asc, None, ["d.asc", "not found"])
    dem("esri_no_header", asc, b"0.1 0.2 0.3\n", ["d.asc"])
    dem("esri_ncols_zero", asc, esri(ncols=0, values=""), ["d.asc", "ncols"])
    dem("esri_ncols_text", asc, esri().replace(b"ncols 3", b"ncols three"), ["d.asc", "ncols"])
    dem("esri_cell_negative", asc, esri(cell="-0.5"), ["d.asc", "cellsize"])
    dem("esri_cell_nan", asc, esri(cell="nan"), ["d.asc", "cellsize"])
    dem("esri_truncated", asc, esri(values="0.1 0.2"), ["d.asc", "file ends"])
    dem("esri_extra_values", asc, esri(values=" ".join(["0.1"] * 10)), ["d.asc", "more values"])
    dem("esri_not_number", asc, esri(values="0.1 x " + " ".join(["0.1"] * 7)), ["d.asc", "not a number"])
    dem("esri_nodata", asc, esri(values="-9999 " + " ".join(["0.1"] * 8), extra="NODATA_value -9999\n"),
        ["d.asc", "NODATA"])
    dem("esri_height_huge", asc, esri(values="1e300 " + " ".join(["0.1"] * 8)), ["d.asc", "1e5"])
    dem("esri_height_inf", asc, esri(values="inf " + " ".join(["0.1"] * 8)), ["d.asc"])
    dem("esri_header_twice", asc, esri(extra="cellsize 0.5\n"), ["d.asc", "twice"])
    dem("esri_unknown_header", asc, esri(extra="bananas 3\n"), ["d.asc"])
    dem("esri_directory", {"type": "esri_ascii", "file": "."}, None, ["not a regular file"])
    gdal = {"type": "gdal", "file": "d.asc"}  # GDAL reads ESRI ASCII too (io/dem_gdal.cpp)
    dem("gdal_missing", gdal, None, ["d.asc", "file not found"])
    dem("gdal_garbage", dict(gdal, file="d.tif"), b"II*\0 not a tiff", ["d.tif", "GDAL cannot open"], "d.tif")
    dem("gdal_nodata", gdal, esri(values="-9999 " + " ".join(["0.1"] * 8), extra="NODATA_value -9999\n"),
        ["d.asc", "row 1 col 1", "NODATA"])
    dem("gdal_band", dict(gdal, band=3), esri(), ["d.asc", "field 'band' = 3"])
    dem("gdal_window_outside", dict(gdal, window=[100, 100, 200, 200]), esri(), ["d.asc", "field 'window'"])
    dem("gdal_window_inverted", dict(gdal, window=[1, 0, 0, 1]), esri(), ["d.asc", "xmin < xmax"])
    dem("gdal_z_scale_zero", dict(gdal, z_scale=0), esri(), ["'terrain.base.z_scale'"])
    dem("gdal_unknown_key", dict(gdal, ofset=[0, 0]), esri(), ["'terrain.base.ofset'", "did you mean 'offset'"])
    dem("gdal_height_huge", dict(gdal, z_offset=2e5), esri(), ["d.asc", "1e5"])
    png = {"type": "png16", "file": "d.png", "cell": 0.5, "z_range": [0, 1]}
    dem("png_missing", png, None, ["d.png", "not found"], "d.png")
    dem("png_not_png", png, b"hello", ["d.png", "not a PNG"], "d.png")
    dem("png_8bit", png, png16(4, 4, depth=8), ["d.png"], "d.png")
    dem("png_rgb", png, png16(4, 4, colour=2), ["d.png"], "d.png")
    dem("png_truncated", png, png16(8, 8, truncate=40), ["d.png"], "d.png")
    dem("png_short_rows", png, png16(8, 8, rows=3), ["d.png"], "d.png")
    dem("png_one_pixel", png, png16(1, 1), ["d.png"], "d.png")
    dem("png_z_reversed", dict(png, z_range=[1, 0]), png16(4, 4), ["d.png", "zmax"], "d.png")
    dem("png_z_huge", dict(png, z_range=[-1e308, 1e308]), png16(4, 4), ["'terrain.base.z_range[0]'"], "d.png")
    dem("png_cell_zero", dict(png, cell=0), png16(4, 4), ["'terrain.base.cell'"], "d.png")
    dem("png_no_z_range", {"type": "png16", "file": "d.png", "cell": 0.5}, png16(4, 4), ["z_range"], "d.png")
    dem("rolling_cell_tiny", {"type": "rolling", "cell": 1e-6, "amplitude": 0.1, "wavelength": 1},
        None, ["'terrain.base.cell'"])
    dem("rolling_amplitude_negative", {"type": "rolling", "cell": 0.1, "amplitude": -1, "wavelength": 1},
        None, ["'terrain.base.amplitude'"])
    dem("base_type_unknown", {"type": "lidar"}, None, ["'terrain.base.type'", "lidar"])
    # --- command line ------------------------------------------------------------------------
    ok_scene = {"scene.json": PRESS}
    for name, argv, subs in [
            ("threads_zero", ["{w}/scene.json", "--out", "{w}/out", "--threads", "0"], ["--threads"]),
            ("threads_negative", ["{w}/scene.json", "--out", "{w}/out", "--threads", "-1"], ["--threads"]),
            ("threads_text", ["{w}/scene.json", "--out", "{w}/out", "--threads", "two"], ["--threads"]),
            ("threads_huge", ["{w}/scene.json", "--out", "{w}/out", "--threads", "100000"], ["--threads"]),
            ("missing_out", ["{w}/scene.json"], ["--out"]),
            ("out_without_value", ["{w}/scene.json", "--out"], ["--out"]),
            ("unknown_flag", ["{w}/scene.json", "--out", "{w}/out", "--bogus"], ["--bogus"]),
            ("no_scene", ["--out", "{w}/out"], ["scene"]),
            ("two_scenes", ["{w}/scene.json", "{w}/scene.json", "--out", "{w}/out"], ["command line"]),
            ("missing_scene", ["{w}/nope.json", "--out", "{w}/out"], ["nope.json", "cannot open"]),
            ("scene_is_directory", ["{w}", "--out", "{w}/out"], ["directory"]),
            ("out_empty", ["{w}/scene.json", "--out", ""], ["--out"]),
            ("out_dot", ["{w}/scene.json", "--out", "."], ["--out", "folder of its own"])]:
        case("command line", name, files=ok_scene, argv=argv, subs=subs)
    cases.append(("command line", "no_subcommand", {}, [], ["subcommand"]))
    cases.append(("command line", "unknown_subcommand", {}, ["frobnicate"], ["command line"]))
    # --- output folders ----------------------------------------------------------------------
    case("output folders", "out_is_file", files={"scene.json": PRESS, "out": b"a file"},
         argv=["{w}/scene.json", "--out", "{w}/out"], subs=["--out", "is a file"])
    case("output folders", "out_foreign_folder", files={"scene.json": PRESS, "out/notes.txt": b"mine"},
         argv=["{w}/scene.json", "--out", "{w}/out"], subs=["--out", "no summary.json"])


def run_case(scm, work, category, name, files, argv, subs):
    w = os.path.join(work, category.replace(" ", "_"), name)
    shutil.rmtree(w, ignore_errors=True)
    os.makedirs(w)
    os.makedirs(os.path.join(w, "sub"))
    for fname, content in files.items():
        path = os.path.join(w, fname)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if isinstance(content, tuple):  # ("sparse", bytes): a large file that takes no disk
            with open(path, "wb") as f:
                f.truncate(content[1])
            continue
        if isinstance(content, (dict, list)):
            content = json.dumps(content).encode()
        open(path, "wb").write(content)
    args = [a.replace("{w}", w) for a in argv]
    cmd = [scm] + (["run"] + args if argv and argv[0] != "frobnicate" else args)
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=120)
    err = p.stderr.decode(errors="replace")
    lines = [l for l in err.splitlines() if l.strip()]
    problems = []
    if p.returncode != 2:
        problems.append("exit %d (want 2)" % p.returncode)
    errors = [l for l in lines if not l.startswith("scm: warning:")]
    if len(errors) != 1 or not errors[0].startswith("scm: error: "):
        problems.append("stderr is not one 'scm: error:' line")
    for s in subs:
        if s not in err:
            problems.append("lacks '%s'" % s)
    for out in ("out", "o"):
        if os.path.exists(os.path.join(w, out, "summary.json")):
            problems.append("summary.json written")
    leftovers = [f for f in os.listdir(w) if f.startswith(".out.")]
    if leftovers:
        problems.append("left %s" % leftovers)
    return problems, (errors[0] if errors else err.strip()[:200])


def failed_run_keeps_old_folder(scm, work):
    """A run that fails midway into an earlier run's folder leaves that folder as it was."""
    w = os.path.join(work, "output_folders", "failed_run_keeps_old")
    shutil.rmtree(w, ignore_errors=True)
    os.makedirs(w)
    good, bad = os.path.join(w, "good.json"), os.path.join(w, "bad.json")
    json.dump(PRESS, open(good, "w"))
    json.dump(with_(PRESS, "dt", 20), open(bad, "w"))  # refused mid-run (the +-21 m range)
    out = os.path.join(w, "out")
    subprocess.run([scm, "run", good, "--out", out, "--no-plot"], stdout=subprocess.DEVNULL, check=True)
    before = {f: open(os.path.join(out, f), "rb").read() for f in sorted(os.listdir(out))}
    p = subprocess.run([scm, "run", bad, "--out", out, "--no-plot"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    after = {f: open(os.path.join(out, f), "rb").read() for f in sorted(os.listdir(out))}
    stray = [f for f in os.listdir(w) if f.startswith(".out.")]
    ok = p.returncode == 2 and before == after and not stray
    return ok, "exit %d, folder %s, %d stray" % (p.returncode, "unchanged" if before == after else "CHANGED", len(stray))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    scm, work = os.path.abspath(sys.argv[1]), os.path.abspath(os.path.join(sys.argv[2], "bad_inputs_table"))
    build()
    if "--list" in sys.argv:
        for c in cases:
            print(c[0], c[1])
        return
    os.makedirs(work, exist_ok=True)
    failed, per = 0, {}
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else None
    for category, name, files, argv, subs in cases:
        if only and only not in name:
            continue
        problems, line = run_case(scm, work, category, name, files, argv, subs)
        per.setdefault(category, [0, 0])[0 if not problems else 1] += 1
        if problems:
            failed += 1
            print("FAIL %s/%s: %s: %s" % (category, name, "; ".join(problems), line))
        else:
            print("ok   %s/%s: %s" % (category, name, line))
    ok, line = failed_run_keeps_old_folder(scm, work)
    per.setdefault("output folders", [0, 0])[0 if ok else 1] += 1
    print(("ok   " if ok else "FAIL ") + "output folders/failed_run_keeps_old: " + line)
    failed += 0 if ok else 1
    total = sum(a + b for a, b in per.values())
    for c, (a, b) in per.items():
        print("%-16s %3d cases, %d failed" % (c, a + b, b))
    print("%d cases, %d failed" % (total, failed))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
