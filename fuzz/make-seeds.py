#!/usr/bin/env python3
"""Writes the committed seed corpora of the fuzz targets (fuzz/seeds/TARGET/)
from the test fixtures and hand-built link frames. Run from anywhere:

    fuzz/make-seeds.py
"""
import io
import os
import struct
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
FIX = os.path.join(HERE, "..", "host-sim", "tests", "fixtures")
SEEDS = os.path.join(HERE, "seeds")
SEP = b"\n--8<--\n"


def put(target, name, data):
    d = os.path.join(SEEDS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def read(*p):
    with open(os.path.join(FIX, *p), "rb") as f:
        return f.read()


# CRC-32C (Castagnoli), reflected, as the link's frame.rs.
def crc32c(data):
    crc = 0xFFFFFFFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ (0x82F63B78 if crc & 1 else 0)
    return crc ^ 0xFFFFFFFF


def cobs(data):
    out, block = bytearray(), bytearray()
    for b in data:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(b)
            if len(block) == 254:
                out += b"\xff" + block
                block = bytearray()
    out += bytes([len(block) + 1]) + block
    return bytes(out)


def frame(kind, seq, payload):
    body = bytes([3, kind])  # protocol version 3 + struct.pack("<H", seq) + payload
    return cobs(body + struct.pack("<I", crc32c(body))) + b"\x00"


def samples(seq, first, values):
    return frame(0x02, seq, struct.pack("<IB", first, len(values)) + b"".join(struct.pack("<f", v) for v in values))


def status(seq, ack, session, next_sample):
    p = struct.pack("<HIIII", ack, session, next_sample, 0, 0)  # digest 0, step 0
    p += bytes([2, 0, 0, 0]) + struct.pack("<ff", 0.0, 0.0)
    p += struct.pack("<II", 0xFFFFFFFF, 0xFFFFFFFF) + bytes([0])
    p += struct.pack("<II", 0, 0) + b"\x00" * 20 + b"\x00" * 4 + b"\x00" * 40
    p += bytes([1]) + struct.pack("<ffII", float("nan"), float("nan"), 0xFFFFFFFF, 0xFFFFFFFF)
    return frame(0x81, seq, p)


def error(seq, ack, code):
    return frame(0x82, seq, struct.pack("<HBB", ack, code, 0))


# Readers.
for name in ["halfsine_2khz.csv", "semicolon_ms.csv", "tab_decel.tsv"]:
    put("csv", name, read("csv", name))
put("csv", "tiny.csv", b"# v0_mps: 5\ntime_s,accel_g\n0,0\n0.0001,-1.5\n0.0002,-3\n")
put("isomme", "T001", read("isomme", "T001", "T001.mme") + SEP + read("isomme", "T001", "Channel", "T001.chn") + SEP + read("isomme", "T001", "Channel", "T001.001"))
put("ev5", "01234", read("ev5", "01234", "01234.EV5").replace(b"01234", b"T") + SEP + read("ev5", "01234", "01234.001"))


def zipped(files):
    b = io.BytesIO()
    with zipfile.ZipFile(b, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files:
            z.writestr(name, data)
    return b.getvalue()


put("zip", "isomme.zip", zipped([("T001/T001.mme", read("isomme", "T001", "T001.mme")), ("T001/Channel/T001.chn", read("isomme", "T001", "Channel", "T001.chn")), ("T001/Channel/T001.001", read("isomme", "T001", "Channel", "T001.001"))]))
put("zip", "ev5.zip", zipped([("01234.EV5", read("ev5", "01234", "01234.EV5")), ("01234.001", read("ev5", "01234", "01234.001"))]))
put("zip", "csv.zip", zipped([("pulse.csv", b"time_s,accel_g\n0,0\n0.0001,-1.5\n0.0002,-3\n")]))

# Link: host frames, device frames, and op streams for the device target.
put("link_decode", "samples", b"\x00" + samples(0, 0, [0.0, -1.5, float("nan")]) + samples(1, 3, [2.5]))
put("link_decode", "fire_reset", frame(0x03, 0, b"") + frame(0x04, 1, b""))
put("link_decode", "status_error", status(0, 0, 7, 3) + error(1, 1, 3))
put("link_host", "replies", b"".join(status(i, i, 0x5EED, 3 * i) for i in range(6)) + error(6, 6, 3))
put("link_host", "noise", bytes(range(256)))
put("link_device", "ops", bytes([3, 7, 1, 0, 3] + [0x11] * 12 + [2, 2, 1] + [0] * 4 + [4, 5, 6, 3, 1, 7, 8, 5, 0, 5, 1, 2, 3, 4, 0]))
put("link_device", "samples", bytes([1, 0, 31] + [0x40] * 128 + [10, 0, 31] + [0x3F] * 128))

# Core: a configuration byte, then ops (see evaluator.rs).
pulse = bytes([0b0000100]) + bytes([0x79]) + bytes(range(0, 250, 16)) * 2 + bytes([4, 5, 6, 1, 2, 3, 0x7D]) + bytes([0] * 16)
put("evaluator", "pulse", pulse)
put("evaluator", "faults", bytes([0b1010101, 0]) + struct.pack("<ffff", float("nan"), float("inf"), -1e38, 5e-45) + bytes([4, 255, 6, 5, 0xF9]) + bytes(range(64)))

# C ABI: a field mask, then the chosen fields' words, then samples.
put("ffi_config", "default", struct.pack("<I", 0) + struct.pack("<ffff", -1.0, -20.0, float("nan"), -300.0))
put("ffi_config", "fields", struct.pack("<I", 0b10001) + struct.pack("<f", 1e-4) + struct.pack("<I", 3) + struct.pack("<ff", -2.0, -40.0))
put("ffi_config", "bad_count", struct.pack("<I", 0b10000) + struct.pack("<I", 9))
