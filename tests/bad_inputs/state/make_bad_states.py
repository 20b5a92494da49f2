#!/usr/bin/env python3
"""Writes the committed state fixtures tests/data/state_v1.csst, state_v2.csst (version 2: body
types and sizes) and state_v3.csst (version 3: checksums) and the malformed state files of this
folder (with EXPECTED.txt) from them.
Layout: src/io/crowd_state.h. Run from anywhere:
    python3 tests/bad_inputs/state/make_bad_states.py
"""
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURE = os.path.join(HERE, "..", "..", "data", "state_v1.csst")
FIXTURE_V2 = os.path.join(HERE, "..", "..", "data", "state_v2.csst")
FIXTURE_V3 = os.path.join(HERE, "..", "..", "data", "state_v3.csst")

CHARACTERS, STYLES, SOURCES, JOINTS, FRAMES, FPS = 2, 2, 3, 3, 3, 30.0
MODEL_FP, SCENE_FP = 0x0123456789ABCDEF, 0xFEDCBA9876543210
HEADER = 64
TINTS = CHARACTERS * 32
FRAME_FLOATS = 7 + CHARACTERS * (4 + STYLES + 2 * SOURCES)
FRAME = 4 * FRAME_FLOATS


def header(magic=b"CSSTATE1", version=1, header_bytes=HEADER, characters=CHARACTERS, styles=STYLES,
           sources=SOURCES, joints=JOINTS, frames=FRAMES, fps=FPS):
    return magic + struct.pack("<IIIIIIQdQQ", version, header_bytes, characters, styles, sources, joints, frames,
                               fps, MODEL_FP, SCENE_FP)


def tints():
    out = b""
    for c in range(CHARACTERS):
        out += struct.pack("<8f", 0.8, 0.2 + 0.1 * c, 0.1, 1.0, 0.2, 0.3, 0.6 - 0.1 * c, 1.0)
    return out


def frame_floats(f):
    """Frame f: camera, then controls, blends, y, y' of every character (values exact in binary32)."""
    v = [0.0, 4.0, -10.0 + f, 0.0, 1.0, 0.0, 40.0]
    for c in range(CHARACTERS):
        v += [1.5 * c + 0.25 * f, 0.5 * f, 0.125 * c, 1.0 + 0.0625 * c]
    for c in range(CHARACTERS):
        v += [1.0, 0.5 * c]
    for c in range(CHARACTERS):
        v += [0.25 * (c + 1) * (s + 1) - 0.5 * f for s in range(SOURCES)]
    for c in range(CHARACTERS):
        v += [-0.125 * (s + 1) + 0.25 * c for s in range(SOURCES)]
    assert len(v) == FRAME_FLOATS
    return v


def frames(n=FRAMES):
    return b"".join(struct.pack("<%df" % FRAME_FLOATS, *frame_floats(f)) for f in range(n))


def good():
    return header() + tints() + frames()


def patch_float(data, offset, value):
    return data[:offset] + struct.pack("<f", value) + data[offset + 4:]


def frame_offset(f, index):
    """Byte offset of float `index` of frame f."""
    return HEADER + TINTS + f * FRAME + 4 * index


CONTROLS = 7
BLENDS = CONTROLS + 4 * CHARACTERS
Y = BLENDS + STYLES * CHARACTERS
YDOT = Y + SOURCES * CHARACTERS

# Version 2: a 72-byte header (body types, character file table bytes), the tints, one character
# file (body type 1) and one body per character; the frames as in version 1.
HEADER_V2 = 72
KNIGHT = b"/crowd/assets/characters/knight.json"
BODY_FP = 0x1122334455667788
BODIES = [(0, 1.0, 1.0), (1, 1.25, 0.875)]


def file_entry(path=KNIGHT, length=None, fingerprint=BODY_FP):
    return struct.pack("<QI", fingerprint, len(path) if length is None else length) + path


def bodies(rows=BODIES):
    return b"".join(struct.pack("<Iff", *r) for r in rows)


def header_v2(types=2, table=None, header_bytes=HEADER_V2, version=2, frames=FRAMES):
    table = len(file_entry()) if table is None else table
    return header(version=version, header_bytes=header_bytes, frames=frames) + struct.pack("<II", types, table)


def good_v2(types=2, table=None, entries=None, rows=BODIES):
    entries = file_entry() if entries is None else entries
    return header_v2(types, table) + tints() + entries + bodies(rows) + frames()


TABLE_V2 = len(file_entry())
BODIES_AT = HEADER_V2 + TINTS + TABLE_V2
FRAMES_V2 = BODIES_AT + 12 * CHARACTERS

# Version 3: version 2 with checksums (zlib's CRC-32, as src/io/checksum.h): the header grows to
# 80 bytes (CRC of the tints, table and bodies at 72, CRC of bytes 0 .. 75 at 76) and every frame
# record ends with the CRC of its floats.
HEADER_V3 = 80
FRAME_V3 = FRAME + 4


def good_v3():
    preamble = tints() + file_entry() + bodies()
    head = header_v2(header_bytes=HEADER_V3, version=3) + struct.pack("<I", zlib.crc32(preamble))
    head += struct.pack("<I", zlib.crc32(head))
    out = head + preamble
    for f in range(FRAMES):
        record = struct.pack("<%df" % FRAME_FLOATS, *frame_floats(f))
        out += record + struct.pack("<I", zlib.crc32(record))
    return out


def flip(data, offset, mask=0x01):
    return data[:offset] + bytes([data[offset] ^ mask]) + data[offset + 1:]


PREAMBLE_V3 = TINTS + TABLE_V2 + 12 * CHARACTERS
FRAMES_V3 = HEADER_V3 + PREAMBLE_V3

g = good()
g2 = good_v2()
g3 = good_v3()
cases = [
    ("empty.csst", b"", "truncated", "zero bytes"),
    ("magic_only.csst", b"CSSTATE1", "truncated", "the magic and nothing else"),
    ("header_cut.csst", g[:40], "truncated", "the header cut at 40 bytes"),
    ("bad_magic.csst", b"CSSTATE9" + g[8:], "bad magic", "another magic"),
    ("model_file.csst", b"CSYNMODL" + g[8:], "bad magic", "a model file's kind of magic"),
    ("text_file.csst", b"this is not a state file at all, it is text\n" * 3, "bad magic", "text"),
    ("version_0.csst", header(version=0) + g[HEADER:], "version 0 is not supported", "version 0"),
    ("version_8.csst", header(version=8) + g[HEADER:], "version 8 is not supported", "a future version"),
    ("version_huge.csst", header(version=0xFFFFFFFF) + g[HEADER:], "is not supported", "version 2^32-1"),
    ("header_bytes_wrong.csst", header(header_bytes=72) + g[HEADER:], "header bytes 72", "header size field"),
    ("characters_zero.csst", header(characters=0) + g[HEADER:], "characters 0 is out of range", "no characters"),
    ("characters_huge.csst", header(characters=0xFFFFFFFF) + g[HEADER:], "characters 4294967295 is out of range",
     "absurd character count"),
    ("styles_zero.csst", header(styles=0) + g[HEADER:], "styles 0 is out of range", "no styles"),
    ("styles_huge.csst", header(styles=100000) + g[HEADER:], "styles 100000 is out of range", "absurd styles"),
    ("sources_zero.csst", header(sources=0) + g[HEADER:], "sources 0 is out of range", "no sources"),
    ("sources_huge.csst", header(sources=65) + g[HEADER:], "sources 65 is out of range", "too many sources"),
    ("joints_zero.csst", header(joints=0) + g[HEADER:], "joints 0 is out of range", "no joints"),
    ("joints_huge.csst", header(joints=5000) + g[HEADER:], "joints 5000 is out of range", "absurd joints"),
    ("frames_zero.csst", header(frames=0) + g[HEADER:HEADER + TINTS], "frames 0 is out of range", "no frames"),
    ("frames_huge.csst", header(frames=2**63) + g[HEADER:], "frames 9223372036854775808 is out of range",
     "absurd frame count (would overflow the size)"),
    ("fps_zero.csst", header(fps=0.0) + g[HEADER:], "fps 0 is not in [1, 1000]", "fps 0"),
    ("fps_nan.csst", header(fps=float("nan")) + g[HEADER:], "fps nan is not in [1, 1000]", "fps NaN"),
    ("fps_inf.csst", header(fps=float("inf")) + g[HEADER:], "fps inf is not in [1, 1000]", "fps infinite"),
    ("fps_huge.csst", header(fps=5000.0) + g[HEADER:], "fps 5000 is not in [1, 1000]", "fps too high"),
    ("truncated_tints.csst", g[:HEADER + 20], "(truncated)", "cut inside the tints"),
    ("truncated_frame.csst", g[:-10], "(truncated)", "the last frame cut short"),
    ("missing_frame.csst", g[:-FRAME], "(truncated)", "one frame fewer than the header says"),
    ("trailing_bytes.csst", g + b"\0\0\0\0", "(trailing bytes)", "four bytes after the last frame"),
    ("extra_frame.csst", g + frames(1), "(trailing bytes)", "one frame more than the header says"),
    ("frames_count_low.csst", header(frames=2) + g[HEADER:], "(trailing bytes)", "header frames 2, data for 3"),
    ("tint_nan.csst", patch_float(g, HEADER + 4, float("nan")), "tints: character 0: not finite", "NaN tint"),
    ("camera_nan.csst", patch_float(g, frame_offset(0, 1), float("nan")), "frame 0: camera: not finite", "NaN camera"),
    ("camera_coincide.csst", patch_float(patch_float(patch_float(g, frame_offset(1, 0), 0.0), frame_offset(1, 1), 1.0),
                                         frame_offset(1, 2), 0.0),
     "frame 1: camera: position and target coincide", "camera at its target"),
    ("fov_zero.csst", patch_float(g, frame_offset(2, 6), 0.0), "frame 2: camera: fov 0 is not in (0, 180)", "fov 0"),
    ("fov_huge.csst", patch_float(g, frame_offset(0, 6), 200.0), "frame 0: camera: fov 200 is not in (0, 180)",
     "fov 200"),
    ("control_inf.csst", patch_float(g, frame_offset(1, CONTROLS + 4), float("inf")),
     "frame 1: character 1: control: not finite", "infinite root x"),
    ("cadence_zero.csst", patch_float(g, frame_offset(0, CONTROLS + 3), 0.0), "frame 0: character 0: cadence 0 is not > 0",
     "cadence 0"),
    ("cadence_negative.csst", patch_float(g, frame_offset(2, CONTROLS + 7), -1.0),
     "frame 2: character 1: cadence -1 is not > 0", "negative cadence"),
    ("blend_negative.csst", patch_float(g, frame_offset(1, BLENDS + 1), -0.5),
     "frame 1: character 0: blend -0.5 is not a finite weight in [0, 1e6]", "negative blend"),
    ("blend_nan.csst", patch_float(g, frame_offset(0, BLENDS + 2), float("nan")),
     "frame 0: character 1: blend nan is not a finite weight in [0, 1e6]", "NaN blend"),
    ("y_nan.csst", patch_float(g, frame_offset(2, Y + 4), float("nan")), "frame 2: character 1: oscillator y not finite",
     "NaN oscillator y"),
    ("ydot_inf.csst", patch_float(g, frame_offset(1, YDOT), float("-inf")),
     "frame 1: character 0: oscillator y' not finite", "infinite oscillator y'"),
    ("camera_far.csst", patch_float(g, frame_offset(0, 0), 2e6), "frame 0: camera: coordinate 2000000 is beyond +-1e6 m",
     "a camera 2,000 km away"),
    ("position_huge.csst", patch_float(g, frame_offset(1, CONTROLS + 1), -3.4e38),
     "frame 1: character 0: position -3.39999995e+38 is beyond +-1e6 m", "a root z of -3.4e38 m"),
    ("heading_huge.csst", patch_float(g, frame_offset(0, CONTROLS + 6), 1e30),
     "frame 0: character 1: heading 1.00000002e+30 is beyond +-1e6 rad", "a heading of 1e30 rad"),
    ("cadence_denormal.csst", patch_float(g, frame_offset(0, CONTROLS + 3), 1e-45),
     "frame 0: character 0: cadence 1.40129846e-45 Hz is not in [0.001, 100]", "a denormal cadence"),
    ("cadence_huge.csst", patch_float(g, frame_offset(2, CONTROLS + 7), 1e9),
     "frame 2: character 1: cadence 1e+09 Hz is not in [0.001, 100]", "a cadence of 1e9 Hz"),
    ("blend_huge.csst", patch_float(g, frame_offset(1, BLENDS + 1), 3.4e38),
     "frame 1: character 0: blend 3.39999995e+38 is not a finite weight in [0, 1e6]", "a blend weight of 3.4e38"),
    ("y_huge.csst", patch_float(g, frame_offset(2, Y + 4), 3.4e38),
     "frame 2: character 1: oscillator y not finite or beyond +-1e6", "an oscillator y of 3.4e38"),
    # Version 2: the header's new fields, the character file table and the bodies.
    ("v2_header_bytes_64.csst", header(version=2) + g[HEADER:], "header bytes 64 (version 2 has 72)",
     "a version-1 header labelled version 2"),
    ("v2_header_cut.csst", g2[:68], "the header alone has 72", "the version-2 header cut at 68 bytes"),
    ("v2_body_types_zero.csst", good_v2(types=0), "body types 0 is out of range [1, 256]", "no body types"),
    ("v2_body_types_huge.csst", good_v2(types=1000), "body types 1000 is out of range [1, 256]",
     "absurd body types"),
    ("v2_table_bytes_low.csst", good_v2(table=5), "character file table bytes 5 is out of range [13, 4108]",
     "a table too short for one file"),
    ("v2_table_bytes_slack.csst", good_v2(table=TABLE_V2 + 4, entries=file_entry() + b"\0" * 4),
     "character file table bytes %d, the 1 files take %d" % (TABLE_V2 + 4, TABLE_V2),
     "four unused bytes after the last file"),
    ("v2_table_cut.csst", g2[:HEADER_V2 + TINTS + 20], "(truncated)", "cut inside the character file table"),
    ("v2_path_zero.csst", good_v2(entries=file_entry(length=0)),
     "character files: body type 1: path bytes 0 is out of range [1, 4096]", "an empty path"),
    ("v2_path_huge.csst", good_v2(entries=file_entry(length=5000)),
     "character files: body type 1: path bytes 5000 is out of range [1, 4096]", "a path length past the limit"),
    ("v2_path_past_table.csst", good_v2(entries=file_entry(length=len(KNIGHT) + 1)),
     "character files: body type 1: path of %d bytes runs past the table" % (len(KNIGHT) + 1),
     "a path length one past the table"),
    ("v2_path_nul.csst", good_v2(entries=file_entry(path=KNIGHT[:5] + b"\0" + KNIGHT[6:])),
     "character files: body type 1: path contains a NUL byte", "a NUL byte in the path"),
    ("v2_body_type_out_of_range.csst", good_v2(rows=[(0, 1.0, 1.0), (2, 1.0, 1.0)]),
     "bodies: character 1: type 2 is not a body type (2 types)", "a body type past the table"),
    ("v2_height_zero.csst", good_v2(rows=[(0, 0.0, 1.0), (1, 1.0, 1.0)]),
     "bodies: character 0: height scale 0 is not in (0, 100]", "height scale 0"),
    ("v2_height_nan.csst", good_v2(rows=[(0, 1.0, 1.0), (1, float("nan"), 1.0)]),
     "bodies: character 1: height scale nan is not in (0, 100]", "NaN height scale"),
    ("v2_width_negative.csst", good_v2(rows=[(0, 1.0, -0.5), (1, 1.0, 1.0)]),
     "bodies: character 0: width scale -0.5 is not in (0, 100]", "negative width scale"),
    ("v2_width_huge.csst", good_v2(rows=[(0, 1.0, 1.0), (1, 1.0, 1000.0)]),
     "bodies: character 1: width scale 1000 is not in (0, 100]", "absurd width scale"),
    ("v2_bodies_cut.csst", g2[:BODIES_AT + 8], "(truncated)", "cut inside the bodies"),
    ("v2_missing_frame.csst", g2[:-FRAME], "(truncated)", "a version-2 file one frame short"),
    ("v2_trailing_bytes.csst", g2 + b"\0\0\0\0", "(trailing bytes)", "four bytes after the last version-2 frame"),
    ("v2_cadence_zero.csst", patch_float(g2, FRAMES_V2 + FRAME + 4 * (CONTROLS + 3), 0.0),
     "frame 1: character 0: cadence 0 is not > 0", "cadence 0 in a version-2 frame (frame offsets)"),
    # Version 3: a damaged byte in each checked part (values that stay valid: only the checksum
    # sees them), and the version field changed.
    ("v3_header_fps_flipped.csst", flip(g3, 40), "header: checksum mismatch", "one bit of fps (30 -> 30.000000000000004)"),
    ("v3_header_crc_flipped.csst", flip(g3, 77), "header: checksum mismatch", "the header's own checksum damaged"),
    ("v3_tint_flipped.csst", flip(g3, HEADER_V3 + 4), "tints, character files and bodies: checksum mismatch",
     "the lowest bit of a tint"),
    ("v3_path_flipped.csst", flip(g3, HEADER_V3 + TINTS + 14, 0x20),
     "tints, character files and bodies: checksum mismatch", "a character file path's letter in another case"),
    ("v3_body_flipped.csst", flip(g3, FRAMES_V3 - 2), "tints, character files and bodies: checksum mismatch",
     "a body's width scale, still in range"),
    ("v3_frame_flipped.csst", flip(g3, FRAMES_V3 + FRAME_V3 + 4 * Y), "frame 1: checksum mismatch",
     "the lowest bit of an oscillator y in frame 1"),
    ("v3_frame_crc_flipped.csst", flip(g3, len(g3) - 1, 0x80), "frame 2: checksum mismatch",
     "the last frame's checksum damaged"),
    ("v3_labelled_v2.csst", g3[:8] + struct.pack("<I", 2) + g3[12:], "header bytes 80 (version 2 has 72)",
     "a version-3 file whose version field says 2"),
    ("v3_missing_crc.csst", g3[:-4], "(truncated)", "the last frame's checksum cut"),
]

if __name__ == "__main__":
    with open(FIXTURE, "wb") as f:
        f.write(g)
    with open(FIXTURE_V2, "wb") as f:
        f.write(g2)
    with open(FIXTURE_V3, "wb") as f:
        f.write(g3)
    for name in os.listdir(HERE):
        if name.endswith(".csst"):
            os.remove(os.path.join(HERE, name))
    rows = ["# One line per malformed state file in this folder (written by make_bad_states.py from",
            "# tests/data/state_v1.csst, state_v2.csst and state_v3.csst): file<TAB>text the message must contain<TAB>defect."]
    for name, data, expect, what in cases:
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(data)
        rows.append("\t".join([name, expect, what]))
    with open(os.path.join(HERE, "EXPECTED.txt"), "w") as f:
        f.write("\n".join(rows) + "\n")
    print("wrote %d bad state files, %s (%d bytes) and %s (%d bytes)" % (len(cases), FIXTURE, len(g), FIXTURE_V2,
                                                                         len(g2)))
