"""Independent Python implementation of the load-cell frame (README "Frame") for the rostests.

Written from the specification, not from lc_frame.h, so that the tests cross-check the C header.
"""
import struct

SYNC = b'\xA5\x5A'
TYPE_SAMPLE = 0x01
FLAG_NOT_READY = 0x01
FLAG_SATURATED = 0x02
FLAG_RESET = 0x04
FLAG_SETTLING = 0x08
FLAG_BUTTON = 0x10
FLAG_RATE_80 = 0x20
FLAG_GAIN_64 = 0x40


def crc16_ccitt_false(data):
    """CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor."""
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def frame(ftype, payload):
    body = bytes([ftype, len(payload)]) + payload
    return SYNC + body + struct.pack('<H', crc16_ccitt_false(body))


def sample(seq, time_us, raw, flags=FLAG_RATE_80):
    payload = struct.pack('<HI', seq & 0xFFFF, time_us & 0xFFFFFFFF) + (raw & 0xFFFFFF).to_bytes(3, 'little')
    return frame(TYPE_SAMPLE, payload + bytes([flags]))


def force(raw, scale, offset, sign):
    return sign * scale * (raw - offset)
