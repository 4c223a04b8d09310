"""A PNG's pixels with the standard library alone (zlib and struct), and whether an image is
blank: what check_report.py asks of Chromium's screenshot.

Reads 8-bit greyscale, RGB and RGBA images, not interlaced (what Chromium writes); anything
else is an error, not a guess.
"""

import struct
import zlib

SIGNATURE = b"\x89PNG\r\n\x1a\n"
CHANNELS = {0: 1, 2: 3, 6: 4}  # colour type -> samples per pixel


def decode(data):
    """(width, height, channels, rows): the rows as bytes, filters undone."""
    if not data.startswith(SIGNATURE):
        raise ValueError("not a PNG")
    pos, idat, header = len(SIGNATURE), [], None
    while pos < len(data):
        (length, kind) = struct.unpack(">I4s", data[pos : pos + 8])
        body = data[pos + 8 : pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if header is None:
        raise ValueError("no IHDR chunk")
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in CHANNELS or interlace != 0:
        raise ValueError(f"unsupported PNG: depth {depth}, colour type {colour}, interlace {interlace}")
    channels = CHANNELS[colour]
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    if len(raw) != height * (stride + 1):
        raise ValueError("truncated image data")
    rows, previous = [], bytes(stride)
    for y in range(height):
        start = y * (stride + 1)
        row = unfilter(raw[start], bytearray(raw[start + 1 : start + 1 + stride]), previous, channels)
        rows.append(row)
        previous = row
    return width, height, channels, rows


def unfilter(kind, row, up, bpp):
    """One scanline with its filter (PNG specification, section 9) undone."""
    n = len(row)
    if kind == 0:
        return bytes(row)
    if kind == 1:
        for i in range(bpp, n):
            row[i] = (row[i] + row[i - bpp]) & 0xFF
    elif kind == 2:
        return bytes((a + b) & 0xFF for a, b in zip(row, up))
    elif kind == 3:
        for i in range(n):
            left = row[i - bpp] if i >= bpp else 0
            row[i] = (row[i] + ((left + up[i]) >> 1)) & 0xFF
    elif kind == 4:
        for i in range(n):
            a = row[i - bpp] if i >= bpp else 0
            b = up[i]
            c = up[i - bpp] if i >= bpp else 0
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            row[i] = (row[i] + pred) & 0xFF
    else:
        raise ValueError(f"unknown filter type {kind}")
    return bytes(row)


def ink(width, height, channels, rows):
    """(the share of pixels unlike the most common colour, the variance of the grey level):
    a blank page has (0, 0)."""
    counts, total, total_sq = {}, 0, 0
    colour_channels = min(channels, 3)
    for row in rows:
        for x in range(0, width * channels, channels):
            pixel = row[x : x + colour_channels]
            counts[pixel] = counts.get(pixel, 0) + 1
            grey = sum(pixel) // colour_channels
            total += grey
            total_sq += grey * grey
    pixels = width * height
    background = max(counts.values())
    mean = total / pixels
    return (pixels - background) / pixels, total_sq / pixels - mean * mean
