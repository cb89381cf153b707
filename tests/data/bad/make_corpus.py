#!/usr/bin/env python3
"""Writes the bad-input corpus (tests/data/bad/) from the good sample files.

Each file is a good input with one defect, the way it turns up in a lab: an export cut off by a
full USB stick, a spreadsheet that saved with the wrong delimiter, a channel renamed in DEWESoft,
a NaN where the amplifier dropped out, ... cases.txt says which tool reads each file and what it
must answer. The files are committed; this script documents (and can redo) how each was made.
Needs only the Python standard library. Run from the repository root:
    python3 tests/data/bad/make_corpus.py
"""
import os
import struct

ROOT = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(ROOT, "..", "..", ".."))
SESSION = os.path.join(REPO, "sample_data", "session", "2026-08-03-bayer-shank")


def read(path, mode="r"):
    with open(os.path.join(REPO, path), mode) as f:
        return f.read()


def write(name, data):
    path = os.path.join(ROOT, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


def log_lines():
    # A comma CSV export with relative time, 493 samples (sample_data/session/...).
    return read(os.path.join(SESSION, "logs", "v350-d100-r1.csv")).splitlines(keepends=True)


def logs():
    lines = log_lines()
    n = len(lines)
    # Cut mid-row: the last line ends after "1.23" (a stick pulled out during the copy).
    text = "".join(lines[:300])
    write("logs/truncated.csv", text + lines[300][:12])
    # Header split by tabs, rows by commas: a spreadsheet that re-saved only the data.
    write("logs/wrong_delimiter.csv", lines[0].replace(",", "\t") + "".join(lines[1:]))
    # Text in a number, line 158 column 3 (an amplifier overload written as a word).
    bad = list(lines)
    cells = bad[157].split(",")
    cells[2] = "OVERLOAD"
    bad[157] = ",".join(cells)
    write("logs/text_in_number.csv", "".join(bad))
    # The draft channel renamed in DEWESoft's setup: "AI 1/Fx" instead of "AI 1/Draft Fx".
    write("logs/missing_channel.csv", lines[0].replace("AI 1/Draft Fx", "AI 1/Fx") + "".join(lines[1:]))
    # NaN and inf in the draft channel (an amplifier drop-out exported as NaN).
    for name, token, row in (("nan_value.csv", "NaN", 211), ("inf_value.csv", "inf", 377)):
        bad = list(lines)
        cells = bad[row - 1].split(",")
        cells[1] = token
        bad[row - 1] = ",".join(cells)
        write("logs/" + name, "".join(bad))
    # A duplicated time stamp (line 101 repeats line 100's time) and time running backwards.
    bad = list(lines)
    t_prev = bad[99].split(",")[0]
    cells = bad[100].split(",")
    cells[0] = t_prev
    bad[100] = ",".join(cells)
    write("logs/duplicated_time.csv", "".join(bad))
    bad = list(lines)
    cells = bad[250].split(",")
    cells[0] = "0.50000"
    bad[250] = ",".join(cells)
    write("logs/backwards_time.csv", "".join(bad))
    write("logs/empty.csv", "")
    write("logs/header_only.csv", lines[0])
    # Not a log at all: bytes of a JPEG saved with a .csv name.
    write("logs/binary_garbage.csv", read(os.path.join(SESSION, "frames", "v350-d100-r1.jpg"), "rb")[:4096])
    # MAT-files: a v5 export cut in half, a v5 header with version 0x0300 and one with 0x0200
    # (v7.3), a v7.3 header (HDF5 signature at 512) over garbage, and a text file named .mat.
    mat = read(os.path.join(SESSION, "logs", "v350-d100-r3.mat"), "rb")
    write("logs/truncated.mat", mat[: len(mat) // 2])
    wrong = bytearray(mat)
    wrong[124:126] = struct.pack("<H", 0x0300)  # No such MAT-file version.
    write("logs/wrong_version.mat", bytes(wrong))
    wrong[124:126] = struct.pack("<H", 0x0200)  # Says v7.3 (HDF5) over a v5 body.
    write("logs/mislabelled_v73.mat", bytes(wrong))
    head = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Aug  3 12:23:05 2026 HDF5 schema 1.00 ."
    head = head.ljust(116, b" ") + b"\0" * 8 + struct.pack("<H", 0x0200) + b"IM"
    head = head.ljust(512, b"\0")
    write("logs/v73_garbage.mat", head + b"\x89HDF\r\n\x1a\n" + b"\xff" * 600)
    write("logs/text_named.mat", "".join(lines[:50]))
    # Damaged sizes inside the first variable (an miMATRIX at byte 128: flags at 136, dimensions
    # at 152 with the row count at 160, the name's tag at 168), which matio would allocate from
    # before reading a byte: a row count of 2^31-1; the same under a damaged descriptive text
    # (matio goes by the endian indicator, not the text); a name 4 GB long.
    huge = bytearray(mat)
    huge[160:164] = struct.pack("<I", 0x7FFFFFFF)
    write("logs/huge_dims.mat", bytes(huge))
    huge[2] = ord("V")  # "MAVLAB": not the text a MATLAB export starts with.
    write("logs/damaged_text_huge_dims.mat", bytes(huge))
    long_name = bytearray(mat)
    long_name[172:176] = struct.pack("<I", 0xFF000019)
    write("logs/huge_name_length.mat", bytes(long_name))
    write("logs/native.dxd", b"DEWESoft binary data file (placeholder bytes of a .dxd)\0" * 4)


def frames():
    jpg = read(os.path.join(SESSION, "frames", "v350-d100-r1.jpg"), "rb")
    # Header bytes overwritten (a file system error): no decoder can start.
    write("frames/corrupt.jpg", jpg[:2] + b"\x00" * 600 + jpg[602:])
    # Cut after a third of the scan (a copy interrupted).
    write("frames/truncated.jpg", jpg[: len(jpg) // 3])
    # frames/no_markers.jpg (a board photographed with the markers covered) needs a JPEG
    # encoder: it is v350-d100-r1.jpg with its upper 45 % (the marker row) painted grey, written
    # by OpenCV (cv::imread, cv::rectangle, cv::imwrite at quality 90); kept as committed.


def draft_config():
    good = read("sample_data/draft/channels.json")
    # A JSON syntax error on line 7 (a missing comma after "sign").
    write("config/bad_json.json", good.replace('"sign": -1.0\n', '"sign": -1.0\n      "unit": "N"\n', 1))
    # A schema violation deep in the file: steady.tolerance is text.
    write("config/deep_violation.json", good.replace('"tolerance": 0.05', '"tolerance": "five percent"'))
    # A manifest with text in a number (line 5, speed).
    man = read("sample_data/draft/manifest.csv").splitlines(keepends=True)
    man[4] = man[4].replace("450,150", "fast,150")
    write("config/manifest_text.csv", "".join(man))


def session_files():
    good = read(os.path.join(SESSION, "session.yaml"))
    # Bad YAML: an unclosed flow mapping in run 12.
    lines = good.splitlines(keepends=True)
    idx = [i for i, l in enumerate(lines) if l.startswith("  - {id:")]
    bad = list(lines)
    bad[idx[11]] = bad[idx[11]].rstrip().rstrip("}") + "\n"
    write("session/bad_yaml.yaml", "".join(bad))
    # A schema violation deep in the file: run 41 has a negative depth.
    bad = list(lines)
    bad[idx[40]] = bad[idx[40]].replace("depth_mm: 200", "depth_mm: -200", 1)
    write("session/deep_violation.yaml", "".join(bad))


def profiles():
    good = read("tests/data/rupture/trapezoid_profile.csv").splitlines(keepends=True)
    bad = list(good)
    bad[30] = bad[30].split(",")[0] + ",nan\n"
    write("profile/nan_depth.csv", "".join(bad))
    bad = list(good)
    bad[20] = bad[20].split(",")[0] + ";-12.5\n"
    write("profile/wrong_delimiter.csv", "".join(bad))
    ij = read("tests/data/rupture/trapezoid_imagej.txt").splitlines(keepends=True)
    bad = list(ij)
    bad[40] = "1040\tabc\n"
    write("profile/imagej_text.txt", "".join(bad))
    write("profile/imagej_truncated.txt", "".join(ij[:60]) + ij[60].split("\t")[0])


def meshes():
    good = read("tests/data/dem/tool_plate.stl")
    first = good.index("vertex ")
    end = good.index("\n", first)
    write("stl/nan_vertex.stl", good[:first] + "vertex nan 0.0175 0.028" + good[end:])
    write("stl/truncated_ascii.stl", good[: len(good) * 2 // 3])
    # Binary: header, a count of 1000 triangles, but bytes for only 2 (a cut download).
    tri = struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0, 0)
    write("stl/binary_short.stl", b"binary stl cut short".ljust(80, b" ") + struct.pack("<I", 1000) + tri * 2)
    # Binary with an infinite vertex coordinate.
    inf_tri = struct.pack("<12fH", 0, 0, 1, float("inf"), 0, 0, 0.01, 0, 0, 0, 0.01, 0, 0)
    write("stl/binary_inf.stl", b"binary stl with inf".ljust(80, b" ") + struct.pack("<I", 2) + tri + inf_tri)


TINY_SCENARIO = """# A tiny scenario (27 spheres in a box) that reads {what}.
name: bad_{stem}
seed: 1
duration: 0.001
domain: {{min: [-0.01, -0.01, -0.01], max: [0.05, 0.05, 0.05]}}
materials:
  - {{name: soil, density: 2177, shear_modulus: 5.63e6, poisson_ratio: 0.32}}
  - {{name: steel, density: 7800, shear_modulus: 5.63e6, poisson_ratio: 0.30}}
pairs:
  - {{materials: [soil, soil], restitution: 0.1, friction: 0.5}}
  - {{materials: [soil, steel], restitution: 0.1, friction: 0.31}}
  - {{materials: [steel, steel], restitution: 0.5, friction: 0.3}}
particles:
  - lattice: {{min: [0, 0, 0], max: [0.04, 0.04, 0.04], count: 27, material: soil,
              diameter: {{distribution: fixed, value: 0.003}}}}
geometry:
  - {{name: bin, material: steel, box: {{min: [0, 0, 0], max: [0.04, 0.04, 0.04], open_top: true}}}}
{extra}output:
  directory: bad_{stem}_out
  energy_interval: 0
  vtk: false
"""


def mesh_scenarios():
    for stem in ("nan_vertex", "truncated_ascii", "binary_short", "binary_inf"):
        extra = "  - {{name: tool, material: steel, stl: {{file: {}.stl}}}}\n".format(stem)
        write("stl/{}.yaml".format(stem), TINY_SCENARIO.format(what="stl/{}.stl".format(stem), stem=stem, extra=extra))
    write("checkpoint/scenario.yaml", TINY_SCENARIO.format(what="a checkpoint (--restart)", stem="restart", extra=""))


def traces():
    good = read("tests/data/dem_traces/liggghts_3rows.txt")
    write("traces/liggghts_text.txt", good.replace("-0.625", "-0.6x25"))
    edem = read("sample_data/dem_traces/edem_tool_force.csv").splitlines(keepends=True)
    write("traces/edem_truncated.csv", "".join(edem[: len(edem) // 2]) + edem[len(edem) // 2][:5])
    # The trace list of soilbin-draft dem-traces: one good EDEM trace, the two bad ones.
    write("traces/list.csv",
          "speed_mm_s,depth_mm,file,format,timestep_s,step_origin,draft_column,draft_sign,geometry\n"
          "400,150,../../../../sample_data/dem_traces/edem_tool_force.csv,edem,,,Fx,-1,\n"
          "450,150,edem_truncated.csv,edem,,,Fx,-1,\n"
          "350,150,liggghts_text.txt,liggghts,2e-5,30000,Fx,-1,\n")


def tables():
    # soilbin-validate: a schema violation deep in a table (line 14: a negative SD) and text in
    # a factor (line 9).
    good = read("sample_data/article/experiment_conditions.csv").splitlines(keepends=True)
    bad = list(good)
    cells = bad[13].split(",")
    cells[3] = "-3.8"
    bad[13] = ",".join(cells)
    write("tables/deep_violation.csv", "".join(bad))
    bad = list(good)
    bad[8] = bad[8].replace(bad[8].split(",")[0], "fast", 1)
    write("tables/text_in_factor.csv", "".join(bad))


def checkpoints():
    # A checkpoint header from another version (99) and one cut after its header.
    head = b"SOILBIN-DEM-CKPT" + struct.pack("<IQ", 99, 0x1234)
    write("checkpoint/other_version.ckpt", head + b"\0" * 64)
    write("checkpoint/header_only.ckpt", b"SOILBIN-DEM-CKPT" + struct.pack("<I", 1))
    write("checkpoint/not_a_checkpoint.ckpt", "energy.csv,not a checkpoint\n")
    # A real checkpoint of checkpoint/scenario.yaml (tests/fuzz/seeds/checkpoint/tiny27.ckpt,
    # written by `soilbin-dem run` with output.checkpoint set) cut inside a block.
    ckpt = read("tests/fuzz/seeds/checkpoint/tiny27.ckpt", "rb")
    write("checkpoint/truncated.ckpt", ckpt[:40000])
    # The same checkpoint, whole and of the right scenario, with one index damaged (a bit flip on
    # disk): the second entry of the neighbour-list offsets set past the list's end.
    write("checkpoint/damaged_index.ckpt", patch_block(ckpt, "nl_offset", 4, struct.pack("<I", 0xFFFFFFF0)))


def patch_block(ckpt, name, at, data):
    # The blocks after the 28-byte header: uint32 name length, name, uint64 byte count, bytes.
    pos = 28
    while pos < len(ckpt):
        (n,) = struct.unpack_from("<I", ckpt, pos)
        block = ckpt[pos + 4:pos + 4 + n].decode()
        (size,) = struct.unpack_from("<Q", ckpt, pos + 4 + n)
        pos += 12 + n
        if block == name:
            return ckpt[:pos + at] + data + ckpt[pos + at + len(data):]
        pos += size
    raise KeyError(name)


def yaml_json():
    good = read("sample_data/dem/shank_small.yaml")
    write("dem/bad_yaml.yaml", good.replace("duration: 0.05", "duration: [0.05"))
    write("dem/deep_violation.yaml", good.replace("friction: 0.31", "friction: high"))
    cal = read("sample_data/calibration/soil_model.yaml")
    write("calibration/bad_yaml.yaml", cal + "\n  broken: [unclosed\n")


def rupture_settings():
    # soilbin-rupture settings: a number past the double range (nlohmann's out_of_range, which
    # used to escape the reader), a value the schema refuses (3 or 4 markers), and a camera
    # calibration file named by the settings with a number past the range.
    good = read("sample_data/rupture/settings.json")
    write("rupture/number_overflow.json", good.replace('"px_per_mm": 2.0', '"px_per_mm": 2e999'))
    write("rupture/deep_violation.json", good.replace('"min_markers": 4', '"min_markers": 2'))
    write("rupture/camera_overflow.json", good.replace(
        '"px_per_mm": 2.0',
        '"px_per_mm": 2.0,\n  "camera_calibration": "overflow_camera.json"'))
    write("rupture/overflow_camera.json", """{
  "image_width_px": 1200,
  "image_height_px": 800,
  "camera_matrix": [[1e999, 0, 599.5], [0, 1000, 399.5], [0, 0, 1]],
  "distortion": {"k1": -0.1, "k2": 0.01, "p1": 0, "p2": 0, "k3": 0}
}
""")


logs()
frames()
draft_config()
session_files()
profiles()
meshes()
mesh_scenarios()
traces()
tables()
checkpoints()
yaml_json()
rupture_settings()
