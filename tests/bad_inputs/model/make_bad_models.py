#!/usr/bin/env python3
"""Writes tests/data/model_v2.csm (the version-2 framing of model_v1.csm, as the encoder writes it)
and the malformed model files in this folder from the committed fixture tests/data/model_v1.csm
(3 joints, 5 DOFs of which 4 learned, 2 sources x 8 samples, 2 styles, a 4x4 LUT) and EXPECTED.txt,
one line per file: name<TAB>text the error must contain<TAB>defect.
tests/io/model_bad_input_test.cpp loads each (load_model must throw InputError starting with the
path); tests/app/CMakeLists.txt runs `crowdsynth render --model` on each (exit 2, one error line
naming the file, no output folder). Run it again after changing the fixture or the format."""
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURE = os.path.join(HERE, '..', '..', 'data', 'model_v1.csm')
base = open(FIXTURE, 'rb').read()


def sections(b):
    """{tag: (header offset, payload offset, payload size)} of the fixture."""
    out, pos = {}, 16
    for _ in range(struct.unpack_from('<I', b, 12)[0]):
        tag, _, size = struct.unpack_from('<4sIQ', b, pos)
        out[tag.decode()] = (pos, pos + 16, size)
        pos = (pos + 16 + size + 3) // 4 * 4
    return out


S = sections(base)
# Field offsets inside the payloads (see encode_model in src/io/model_file.cpp).
JOINT0 = 4                 # SKEL: u32 count, then per joint i32 parent, 3 f32 offset, u8 end site, u16 name length, name
DOF0 = 4                   # DOFS: u32 count, then per DOF u8 kind, i32 joint, u8 axis, u8 learned, f32 fill
SRC_SAMPLES = 8            # SRCS: u32 sources, u32 samples, sources x samples f32, learned x sources f32 delays
SRC_DELAYS = 8 + 2 * 8 * 4
STYLE0 = 4                 # STYL: u32 count, then per style u16 name length, name, 7 f32, means, weights
name_len = struct.unpack_from('<H', base, S['STYL'][1] + STYLE0)[0]
STYLE0_FLOATS = STYLE0 + 2 + name_len   # cycle duration, speed, curvature, 4 contact phases
STYLE0_MEANS = STYLE0_FLOATS + 7 * 4
STYLE0_WEIGHTS = STYLE0_MEANS + 4 * 4


def put(b, section, offset, fmt, value):
    b = bytearray(b)
    struct.pack_into(fmt, b, S[section][1] + offset if section else offset, value)
    return bytes(b)


def header_field(section, offset, fmt, value):  # in a section's 16-byte header
    b = bytearray(base)
    struct.pack_into(fmt, b, S[section][0] + offset, value)
    return bytes(b)


def to_v2(b):
    """The version-2 framing of a version-1 file (src/io/model_file.h): a CRC-32 of the header's 16
    bytes after them, each section's flags word replaced by the CRC-32 of its other bytes."""
    head = b[:8] + struct.pack('<I', 2) + b[12:16]
    out, pos = bytearray(head + struct.pack('<I', zlib.crc32(head))), 16
    for _ in range(struct.unpack_from('<I', b, 12)[0]):
        size = struct.unpack_from('<Q', b, pos + 8)[0]
        end = (pos + 16 + size + 3) // 4 * 4
        section = b[pos:end]
        crc = zlib.crc32(section[8:], zlib.crc32(section[:4]))
        out += section[:4] + struct.pack('<I', crc) + section[8:]
        pos = end
    return bytes(out)


FIXTURE_V2 = os.path.join(HERE, '..', '..', 'data', 'model_v2.csm')
v2 = to_v2(base)
S2 = {tag: (h + 4, p + 4, n) for tag, (h, p, n) in S.items()}  # the header is 4 bytes longer


def flip(b, offset, mask=0x01):
    return b[:offset] + bytes([b[offset] ^ mask]) + b[offset + 1:]


nan, inf = float('nan'), float('inf')
cases = [
    # (file, bytes, expected text, defect)
    ('empty.csm', b'', 'truncated', 'zero bytes'),
    ('magic_only.csm', base[:8], 'truncated', 'the magic and nothing else'),
    ('header_truncated.csm', base[:14], 'truncated', 'the header cut in the section count'),
    ('bad_magic.csm', b'CSYNMODX' + base[8:], 'bad magic', 'last magic byte changed'),
    ('text_file.csm', b'HIERARCHY\nROOT Hips\n{\n}\n', 'bad magic', 'a BVH text, not a model'),
    ('version_0.csm', put(base, None, 8, '<I', 0), 'model file version 0 is not supported', 'version 0'),
    ('version_3.csm', put(base, None, 8, '<I', 3), 'model file version 3 is not supported', 'a future version'),
    ('version_2_unchecked.csm', put(base, None, 8, '<I', 2), 'header: checksum mismatch', 'a version-1 file labelled version 2'),
    ('version_huge.csm', put(base, None, 8, '<I', 0xFFFFFFFF), 'model file version 4294967295', 'version 2^32-1'),
    ('section_count_huge.csm', put(base, None, 12, '<I', 0xFFFFFFFF), 'section count 4294967295 exceeds the limit 64', 'absurd section count'),
    ('section_count_zero.csm', put(base, None, 12, '<I', 0), 'bytes after the last section', 'no sections declared, all present'),
    ('section_count_plus_one.csm', put(base, None, 12, '<I', 8), 'section 7: truncated', 'one section more than the file has'),
    ('section_header_truncated.csm', base[:S['DOFS'][0] + 10], 'section 1: truncated', 'cut inside the second section header'),
    ('payload_truncated.csm', base[:S['SRCS'][1] + 40], 'section 2: payload of 104 bytes runs past the end', 'cut inside the SRCS payload'),
    ('last_byte_missing.csm', base[:-1], 'section 6: padding after the payload is missing', 'one byte short (of the final padding)'),
    ('last_payload_byte_missing.csm', base[:-3], 'section 6: payload of 30 bytes runs past the end', 'padding and the last payload byte cut'),
    ('section_size_huge.csm', header_field('SKEL', 8, '<Q', 1 << 62), 'section 0: payload of 4611686018427387904 bytes runs past the end', 'absurd payload size'),
    ('section_size_short.csm', header_field('SKEL', 8, '<Q', 80), 'section 1: unsupported flags', 'SKEL size one byte short: the next header is read 4 bytes early'),
    ('section_size_long.csm', header_field('SKEL', 8, '<Q', 84), 'section SKEL: 3 unexpected bytes at the end', 'SKEL size eats the padding'),
    ('section_flags.csm', header_field('DOFS', 4, '<I', 1), 'section 1: unsupported flags', 'non-zero section flags'),
    ('duplicate_section.csm', header_field('DOFS', 0, '<4s', b'SKEL'), 'section 1: duplicate section', 'two SKEL sections'),
    ('missing_osci.csm', header_field('OSCI', 0, '<4s', b'XXXX'), 'missing section OSCI', 'the OSCI section renamed'),
    ('trailing_bytes.csm', base + b'\0\0\0\0', '4 bytes after the last section', 'four zero bytes appended'),
    ('joint_count_huge.csm', put(base, 'SKEL', 0, '<I', 1000000), 'joint count 1000000 exceeds the limit 1024', 'absurd joint count'),
    ('joint_count_plus_one.csm', put(base, 'SKEL', 0, '<I', 4), 'section SKEL: truncated', 'one joint more than stored'),
    ('joint_name_huge.csm', put(base, 'SKEL', JOINT0 + 17, '<H', 60000), 'joint: name longer than 256', 'name length 60000'),
    ('joint_parent_out_of_range.csm', put(base, 'SKEL', JOINT0, '<i', 7), 'skeleton:', 'root joint parent 7 of 3'),
    ('joint_end_site_with_child.csm', put(base, 'SKEL', JOINT0 + 25 + 16, '<B', 1), "joint 'femur' is an End Site but has children ('femur_end')", 'a joint with a child flagged End Site (export-bvh ended exit 1 naming no file; issue 18, item 8)'),
    ('joint_end_site_flag_two.csm', put(base, 'SKEL', JOINT0 + 25 + 16, '<B', 2), "joint 'femur' has end-site flag 2 (must be 0 or 1)", 'end-site flag 2'),
    ('joint_offset_nan.csm', put(base, 'SKEL', JOINT0 + 4, '<f', nan), 'offset is not finite', 'NaN offset'),
    ('joint_offset_inf.csm', put(base, 'SKEL', JOINT0 + 8, '<f', inf), 'offset is not finite', 'infinite offset'),
    ('dof_count_huge.csm', put(base, 'DOFS', 0, '<I', 0x7FFFFFFF), 'DOF count 2147483647 exceeds the limit 4096', 'absurd DOF count'),
    ('dof_kind_unknown.csm', put(base, 'DOFS', DOF0, '<B', 7), 'DOF 0: unknown kind 7', 'DOF kind 7'),
    ('dof_joint_out_of_range.csm', put(base, 'DOFS', DOF0 + 1, '<i', 9999), 'DOF 0: joint index out of range', 'DOF joint 9999 of 3'),
    ('dof_joint_negative.csm', put(base, 'DOFS', DOF0 + 1, '<i', -2), 'DOF 0: joint index out of range', 'DOF joint -2'),
    ('dof_axis_out_of_range.csm', put(base, 'DOFS', DOF0 + 5, '<B', 5), 'DOF 0: axis out of range', 'axis 5'),
    ('dof_fill_nan.csm', put(base, 'DOFS', DOF0 + 7, '<f', nan), 'DOF 0: fill value is not finite', 'NaN fill value'),
    ('source_count_huge.csm', put(base, 'SRCS', 0, '<I', 1000), 'source count 1000 exceeds the limit 64', 'absurd source count'),
    ('source_count_zero.csm', put(base, 'SRCS', 0, '<I', 0), 'section SRCS: 96 unexpected bytes at the end', 'zero sources, data left over'),
    ('samples_huge.csm', put(base, 'SRCS', 4, '<I', 100000), 'samples per cycle 100000 exceeds the limit 4096', 'absurd sample count'),
    ('samples_too_many.csm', put(base, 'SRCS', 4, '<I', 4000), 'source samples: truncated (needs 8000 values)', 'more samples than stored'),
    ('source_sample_nan.csm', put(base, 'SRCS', SRC_SAMPLES + 12, '<f', nan), 'source samples are not finite', 'NaN source sample'),
    ('source_sample_inf.csm', put(base, 'SRCS', SRC_SAMPLES, '<f', -inf), 'source samples are not finite', '-Inf source sample'),
    ('delay_nan.csm', put(base, 'SRCS', SRC_DELAYS + 4, '<f', nan), 'delays are not finite', 'NaN delay'),
    ('style_count_huge.csm', put(base, 'STYL', 0, '<I', 100000), 'style count 100000 exceeds the limit 256', 'absurd style count'),
    ('style_count_zero.csm', put(base, 'STYL', 0, '<I', 0), 'section STYL: 169 unexpected bytes at the end', 'zero styles, data left over'),
    ('style_cycle_nan.csm', put(base, 'STYL', STYLE0_FLOATS, '<f', nan), 'cycle duration outside 0.2..5 s', 'NaN cycle duration'),
    ('style_cycle_zero.csm', put(base, 'STYL', STYLE0_FLOATS, '<f', 0.0), 'cycle duration outside 0.2..5 s', 'zero cycle duration'),
    ('style_speed_negative.csm', put(base, 'STYL', STYLE0_FLOATS + 4, '<f', -1.0), 'speed outside 0..10 m/s', 'negative speed'),
    ('style_contact_phase.csm', put(base, 'STYL', STYLE0_FLOATS + 12, '<f', 1.5), 'contact phase outside 0..1', 'contact phase 1.5'),
    ('style_weight_inf.csm', put(base, 'STYL', STYLE0_WEIGHTS, '<f', inf), 'values are not finite', 'infinite style weight'),
    ('style_mean_nan.csm', put(base, 'STYL', STYLE0_MEANS, '<f', nan), 'values are not finite', 'NaN style mean'),
    ('oscillator_dt_nan.csm', put(base, 'OSCI', 40, '<d', nan), 'oscillator parameters are not finite', 'NaN dt'),
    ('oscillator_dt_tiny.csm', put(base, 'OSCI', 40, '<d', 1e-9), 'oscillator dt 1e-09 s is outside', 'dt 1e-9 s (a 0.3 s export took 28 s; issue 18, item 7)'),
    ('oscillator_dt_denormal.csm', put(base, 'OSCI', 40, '<d', 1e-310), 'oscillator dt 1e-310 s is outside', 'a denormal dt (the substep count overflowed an int)'),
    ('oscillator_dt_huge.csm', put(base, 'OSCI', 40, '<d', 0.5), 'oscillator dt 0.5 s is outside', 'dt 0.5 s'),
    ('oscillator_lambda_negative.csm', put(base, 'OSCI', 0, '<d', -1.0), 'oscillator parameters out of range', 'negative lambda'),
    ('oscillator_lambda_huge.csm', put(base, 'OSCI', 0, '<d', 1e300), 'lambda 1e+300 is outside [1e-06, 10000]', 'lambda 1e300 (inf as a float on the GPU)'),
    ('oscillator_w0_denormal.csm', put(base, 'OSCI', 16, '<d', 1e-310), 'w0 1e-310 is outside [1e-06, 10000]', 'a denormal eigenfrequency'),
    ('oscillator_beta_huge.csm', put(base, 'OSCI', 32, '<d', 1e5), 'beta 100000 is outside [0, 10000]', 'between-character coupling 1e5'),
    ('oscillator_unstable.csm', put(base, 'OSCI', 0, '<d', 1e4), 'is not below the RK4 stability bound', 'lambda 1e4: RK4 at the model dt diverges'),
    ('dof_fill_huge.csm', put(base, 'DOFS', DOF0 + 7, '<f', 3.4e38), 'DOF 0: fill value is not finite or beyond +-1e6', 'a fill value of 3.4e38'),
    ('source_sample_huge.csm', put(base, 'SRCS', SRC_SAMPLES + 4, '<f', -3.4e38), 'source samples are not finite or beyond +-1e6', 'a source sample of -3.4e38'),
    ('delay_huge.csm', put(base, 'SRCS', SRC_DELAYS, '<f', 1e30), 'delays are not finite or beyond +-1e6', 'a delay of 1e30 samples'),
    ('style_weight_huge.csm', put(base, 'STYL', STYLE0_WEIGHTS + 4, '<f', 3.4e38), 'values are not finite or beyond +-1e6', 'a style weight of 3.4e38'),
    ('style_curvature_huge.csm', put(base, 'STYL', STYLE0_FLOATS + 8, '<f', 1e30), 'curvature outside -360..360 degrees per cycle', 'a curvature of 1e30 degrees per cycle'),
    ('lut_extent_denormal.csm', put(base, 'LUTS', 4, '<f', 1e-45), 'LUT extent must be > 0 and in [0.001, 1000]', 'a denormal LUT extent'),
    ('lut_amplitude_huge.csm', put(base, 'LUTS', 8, '<f', 3.4e38), 'LUT amplitude must be > 0 and in [0.001, 1000]', 'a LUT amplitude of 3.4e38'),
    ('lut_period_factor_low.csm', put(base, 'LUTS', 12, '<f', 0.4), 'LUT period factor outside 0.5..2', 'a period factor of 0.4'),
    ('lut_value_huge.csm', put(base, 'LUTS', 16 + 8, '<f', 3.4e38), 'LUT values are not finite or beyond +-1e6', 'a LUT value of 3.4e38'),
    ('lut_resolution_huge.csm', put(base, 'LUTS', 0, '<I', 5000), 'LUT resolution 5000 exceeds the limit 1024', 'absurd LUT resolution'),
    ('lut_resolution_large.csm', put(base, 'LUTS', 0, '<I', 1000), 'LUT data: truncated', 'LUT larger than stored'),
    ('lut_extent_nan.csm', put(base, 'LUTS', 4, '<f', nan), 'LUT extent must be > 0', 'NaN LUT extent'),
    ('lut_value_nan.csm', put(base, 'LUTS', 16 + 8, '<f', nan), 'LUT values are not finite', 'NaN LUT value'),
    ('provenance_length_huge.csm', put(base, 'PROV', 0, '<I', 0xFFFFFFFF), 'provenance length 4294967295 exceeds the limit', 'absurd provenance length'),
    ('provenance_length_long.csm', put(base, 'PROV', 0, '<I', 1000), 'section PROV: truncated', 'provenance longer than stored'),
    # Version 2 (issue 18, item 11): one damaged byte whose value stays valid, which only the
    # checksum sees, in the header and in each section, and the version field changed.
    ('v2_section_count_flipped.csm', flip(v2, 12), 'header: checksum mismatch', 'section count 7 -> 6'),
    ('v2_header_crc_flipped.csm', flip(v2, 19, 0x80), 'header: checksum mismatch', "the header's own checksum damaged"),
    ('v2_skel_offset_flipped.csm', flip(v2, S2['SKEL'][1] + JOINT0 + 4), 'section 0 (SKEL): checksum mismatch', 'the lowest bit of a joint offset'),
    ('v2_skel_tag_flipped.csm', flip(v2, S2['SKEL'][0], 0x80), 'section 0 (tag 0x4c454bd3): checksum mismatch', 'a damaged tag, not printable'),
    ('v2_dof_fill_flipped.csm', flip(v2, S2['DOFS'][1] + DOF0 + 2 * 11 + 7), 'section 1 (DOFS): checksum mismatch', "the lowest bit of DOF 2's fill"),
    ('v2_source_sample_flipped.csm', flip(v2, S2['SRCS'][1] + SRC_SAMPLES + 8), 'section 2 (SRCS): checksum mismatch', 'the lowest bit of a source sample'),
    ('v2_style_weight_flipped.csm', flip(v2, S2['STYL'][1] + STYLE0_WEIGHTS + 1), 'section 3 (STYL): checksum mismatch', 'a style weight changed a little'),
    ('v2_oscillator_dt_flipped.csm', flip(v2, S2['OSCI'][1] + 40), 'section 4 (OSCI): checksum mismatch', 'the lowest bit of dt'),
    ('v2_lut_value_flipped.csm', flip(v2, S2['LUTS'][1] + 16 + 40 + 2), 'section 5 (LUTS): checksum mismatch', 'a LUT value changed, finite and in range (the 200 flips of the issue)'),
    ('v2_provenance_flipped.csm', flip(v2, S2['PROV'][1] + 6, 0x20), 'section 6 (PROV): checksum mismatch', 'a provenance letter in another case'),
    ('v2_padding_flipped.csm', flip(v2, len(v2) - 1), 'section 6 (PROV): checksum mismatch', 'the final padding byte not zero'),
    ('v2_size_plus_four.csm', v2[:S2['SKEL'][0] + 8] + struct.pack('<Q', S2['SKEL'][2] + 4) + v2[S2['SKEL'][0] + 16:], 'section 0 (SKEL): checksum mismatch', 'SKEL size 4 bytes too long'),
    ('v2_labelled_v1.csm', v2[:8] + struct.pack('<I', 1) + v2[12:], 'section 0: unsupported flags', 'a version-2 file whose version field says 1'),
]

with open(FIXTURE_V2, 'wb') as out:
    out.write(v2)
for old in os.listdir(HERE):
    if old.endswith('.csm'):
        os.remove(os.path.join(HERE, old))
with open(os.path.join(HERE, 'EXPECTED.txt'), 'w') as f:
    f.write('# One line per malformed model file in this folder (written by make_bad_models.py from\n'
            '# tests/data/model_v1.csm and its version-2 framing, tests/data/model_v2.csm): file<TAB>text the message must contain<TAB>defect.\n')
    for name, data, text, defect in cases:
        assert data != base, name
        with open(os.path.join(HERE, name), 'wb') as out:
            out.write(data)
        f.write(f'{name}\t{text}\t{defect}\n')
print(f'wrote {len(cases)} files')
