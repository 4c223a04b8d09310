"""pixels.py against images built here: every filter type undone, and a blank image told from a
drawn one (run by ../run.sh before Chromium's screenshot relies on it)."""

import struct
import unittest
import zlib

import pixels


def encode(width, height, image, filters):
    """An RGB PNG of `image` (rows of (r, g, b)), row y filtered with filters[y % len]."""
    raw, previous = b"", bytes(width * 3)
    for y, row in enumerate(image):
        line = bytes(v for p in row for v in p)
        kind = filters[y % len(filters)]
        out = bytearray()
        for i, v in enumerate(line):
            a = line[i - 3] if i >= 3 else 0
            b = previous[i]
            c = previous[i - 3] if i >= 3 else 0
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            paeth = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            out.append((v - [0, a, b, (a + b) >> 1, paeth][kind]) & 0xFF)
        raw += bytes([kind]) + bytes(out)
        previous = line

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return pixels.SIGNATURE + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


class Png(unittest.TestCase):
    def test_every_filter_is_undone(self):
        image = [[((x * 37 + y) % 256, (x * y) % 256, (200 - x) % 256) for x in range(9)] for y in range(10)]
        width, height, channels, rows = pixels.decode(encode(9, 10, image, [0, 1, 2, 3, 4]))
        self.assertEqual((width, height, channels), (9, 10, 3))
        self.assertEqual(rows, [bytes(v for p in row for v in p) for row in image])

    def test_a_blank_image_has_no_ink_and_a_drawn_one_has(self):
        blank = [[(255, 255, 255)] * 20 for _ in range(20)]
        self.assertEqual(pixels.ink(*pixels.decode(encode(20, 20, blank, [4]))), (0.0, 0.0))
        drawn = [row[:] for row in blank]
        for i in range(20):
            drawn[i][i] = drawn[i][19 - i] = (0, 0, 0)
        share, variance = pixels.ink(*pixels.decode(encode(20, 20, drawn, [1, 4])))
        self.assertAlmostEqual(share, 40 / 400)
        self.assertGreater(variance, 100)

    def test_what_is_not_a_png_is_an_error(self):
        with self.assertRaises(ValueError):
            pixels.decode(b"GIF89a")


if __name__ == "__main__":
    unittest.main()
