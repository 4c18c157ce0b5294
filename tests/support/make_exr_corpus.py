#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Writes the hostile OpenEXR files of this folder, each named after what it breaks. Every one
# must be refused by hdrtone with one clean hdrtone::Error (tests/io/exr_corpus_test.cpp).
# Run from anywhere: python3 tests/support/make_exr_corpus.py (writes tests/corpus/exr/)
import os
import struct
import zlib

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "corpus", "exr")


def attr(name, type_, value):
    return name.encode() + b"\0" + type_.encode() + b"\0" + struct.pack("<i", len(value)) + value


def chlist(channels):  # [(name, type, xs, ys)]
    out = b""
    for name, t, xs, ys in channels:
        out += name.encode() + b"\0" + struct.pack("<iBBBBii", t, 0, 0, 0, 0, xs, ys)
    return out + b"\0"


def box(x0, y0, x1, y1):
    return struct.pack("<iiii", x0, y0, x1, y1)


RGB_HALF = [("B", 1, 1, 1), ("G", 1, 1, 1), ("R", 1, 1, 1)]


def header(w=4, h=4, compression=0, channels=None, extra=b"", data_window=None, tiles=None, end=True):
    channels = channels or RGB_HALF
    dw = data_window or box(0, 0, w - 1, h - 1)
    out = attr("channels", "chlist", chlist(channels))
    out += attr("compression", "compression", bytes([compression]))
    out += attr("dataWindow", "box2i", dw)
    out += attr("displayWindow", "box2i", dw)
    out += attr("lineOrder", "lineOrder", b"\0")
    out += attr("pixelAspectRatio", "float", struct.pack("<f", 1))
    out += attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0))
    out += attr("screenWindowWidth", "float", struct.pack("<f", 1))
    if tiles:
        out += attr("tiles", "tiledesc", struct.pack("<IIB", *tiles))
    out += extra
    return out + (b"\0" if end else b"")


def magic(flags=0):
    return b"\x76\x2f\x31\x01" + struct.pack("<I", 2 | flags)


def scanline_file(w, h, blocks, compression=0, lines=1, extra=b"", hdr=None):
    """blocks: list of (y, data); the offset table points at them in order."""
    head = magic() + (hdr if hdr is not None else header(w, h, compression, extra=extra))
    table_at = len(head)
    pos = table_at + 8 * len(blocks)
    table, body = b"", b""
    for y, data in blocks:
        table += struct.pack("<Q", pos + len(body))
        body += struct.pack("<ii", y, len(data)) + data
    return head + table + body


def zip_encode(raw):
    n = len(raw)
    t = bytearray(raw[0::2] + raw[1::2])
    prev = t[0] if n else 0
    for i in range(1, n):
        cur = t[i]
        t[i] = (cur - prev + 128) & 0xFF
        prev = cur
    return zlib.compress(bytes(t))


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


def main():
    w, h = 4, 4
    row = bytes(3 * w * 2)  # one line of HALF zeros, B G R
    good = [(y, row) for y in range(h)]

    # The offset table's first entry points past the end of the file.
    f = bytearray(scanline_file(w, h, good))
    at = len(magic() + header(w, h))
    f[at:at + 8] = struct.pack("<Q", len(f) + 1000)
    write("offset-table-outside-file.exr", bytes(f))

    # The offset table is cut by the end of the file.
    write("truncated-offset-table.exr", scanline_file(w, h, good)[:at + 12])

    # Tiled, 16384 x 16384 in 1 x 1 tiles, mipmapped: 358 million offsets, in a 400-byte file.
    hdr = header(16384, 16384, 0, tiles=(1, 1, 1))
    write("tile-count-overflow.exr", magic(0x200) + hdr + struct.pack("<Q", 0) * 8)

    # A tiled file whose tile claims level (1, 0) where level (0, 0) belongs.
    hdr = header(4, 4, 0, tiles=(4, 4, 0))
    head = magic(0x200) + hdr
    tile = struct.pack("<iiiii", 0, 0, 1, 0, len(bytes(4 * 4 * 6))) + bytes(4 * 4 * 6)
    write("tile-wrong-level.exr", head + struct.pack("<Q", len(head) + 8) + tile)

    # PIZ: the Huffman table claims codes 0 .. 70000, more than the 65537 that exist.
    raw_size = 16 * 3 * w * 2
    bitmap = struct.pack("<HH", 0, 0) + b"\x01"
    huff = struct.pack("<IIIII", 0, 70000, 10, 100, 0) + bytes(10)
    piz = bitmap + struct.pack("<i", len(huff)) + huff
    hdr = header(w, 16, 4)
    head = magic() + hdr
    write("piz-huffman-more-codes-than-exist.exr", head + struct.pack("<Q", len(head) + 8) + struct.pack("<ii", 0, len(piz)) + piz)

    # ZIP: the block inflates to more than its 16 lines hold.
    z = zip_encode(bytes(3 * w * 2 * 16 * 4))  # four times too much
    hdr = header(w, 16, 3)
    head = magic() + hdr
    write("zip-inflates-past-block-size.exr", head + struct.pack("<Q", len(head) + 8) + struct.pack("<ii", 0, len(z)) + z)

    # ZIP: a block whose Adler-32 is wrong.
    z = bytearray(zip_encode(bytes(3 * w * 2 * 16)))
    z[-1] ^= 0xFF
    write("zip-bad-checksum.exr", head + struct.pack("<Q", len(head) + 8) + struct.pack("<ii", 0, len(z)) + bytes(z))

    # ZIP: a tiny block that claims to hold a 4096-wide, 16-line block of 6 channels (a bomb).
    hdr = header(4096, 16, 3, channels=[(c, 2, 1, 1) for c in "ABGRXZ"])
    head = magic() + hdr
    z = zip_encode(bytes(64))
    write("zip-bomb-ratio.exr", head + struct.pack("<Q", len(head) + 8) + struct.pack("<ii", 0, len(z)) + z)

    # RLE: a run that goes past the block's size.
    rle = bytes([127, 0]) * 3
    hdr = header(w, h, 1)
    write("rle-run-past-block.exr", scanline_file(w, h, [(y, rle) for y in range(h)], 1, hdr=hdr))

    # RLE: a literal run longer than the data.
    write("rle-literal-past-data.exr", scanline_file(w, h, [(y, bytes([0x90, 1, 2])) for y in range(h)], 1, hdr=hdr))

    # The header's attribute list has no terminating NUL: the file ends inside it.
    write("header-without-end.exr", magic() + header(w, h, end=False))

    # An attribute claims more bytes than the file has.
    bad = magic() + b"channels\0chlist\0" + struct.pack("<i", 1 << 30) + chlist(RGB_HALF)
    write("attribute-size-past-end.exr", bad)

    # A channel with x sampling 0.
    write("channel-sampling-0.exr", scanline_file(w, h, good, hdr=header(w, h, channels=[("B", 1, 1, 1), ("G", 1, 0, 1), ("R", 1, 1, 1)])))

    # Channels out of alphabetical order (and so possibly duplicated).
    write("channels-unsorted.exr", scanline_file(w, h, good, hdr=header(w, h, channels=[("R", 1, 1, 1), ("G", 1, 1, 1), ("B", 1, 1, 1)])))

    # Pixel type 3.
    write("channel-type-3.exr", scanline_file(w, h, good, hdr=header(w, h, channels=[("B", 3, 1, 1), ("G", 1, 1, 1), ("R", 1, 1, 1)])))

    # A data window with max below min.
    write("data-window-inverted.exr", scanline_file(w, h, good, hdr=header(w, h, data_window=box(10, 0, 2, 3))))

    # 65000 x 65000 pixels in a tiny file.
    write("bomb-65000x65000.exr", scanline_file(w, h, good, hdr=header(65000, 65000)))

    # A data window whose width overflows 32 bits.
    write("data-window-width-overflow.exr", scanline_file(w, h, good, hdr=header(w, h, data_window=box(-2147483647, 0, 2147483647, 0))))

    # A chunk that claims a negative size, and one that claims more than is left.
    f = bytearray(scanline_file(w, h, good))
    first = struct.unpack("<Q", f[at:at + 8])[0]
    f[first + 4:first + 8] = struct.pack("<i", -5)
    write("chunk-size-negative.exr", bytes(f))
    f[first + 4:first + 8] = struct.pack("<i", 1 << 30)
    write("chunk-size-past-end.exr", bytes(f))

    # A chunk that starts at line 3 where line 0 belongs.
    write("chunk-wrong-line.exr", scanline_file(w, h, [(3, row)] + good[1:]))

    # NONE compression with a block one byte short.
    write("none-block-short.exr", scanline_file(w, h, [(0, row[:-1])] + good[1:]))

    # DWAA and a compression number beyond the known ones: refused by name.
    write("dwaa-compression.exr", scanline_file(w, h, good, hdr=header(w, h, 8)))
    write("compression-200.exr", scanline_file(w, h, good, hdr=header(w, h, 200)))

    # Deep data (the non-image flag).
    write("deep-data-flag.exr", magic(0x800) + header(w, h) + bytes(40))

    # Multi-part without the chunkCount and type attributes.
    write("multipart-without-chunkcount.exr", magic(0x1000) + header(w, h, extra=attr("name", "string", b"a")) + b"\0" + bytes(40))

    # chunkCount disagrees with the data window.
    extra = attr("chunkCount", "int", struct.pack("<i", 1000)) + attr("name", "string", b"a") + attr("type", "string", b"scanlineimage")
    write("chunkcount-mismatch.exr", magic(0x1000) + header(w, h, extra=extra) + b"\0" + bytes(8 * 4 + 40))

    # Version 3.
    write("version-3.exr", b"\x76\x2f\x31\x01" + struct.pack("<I", 3) + header(w, h))

    # An image with no R, G, B or Y channel.
    write("no-colour-channels.exr", scanline_file(w, h, good, hdr=header(w, h, channels=[("A", 1, 1, 1), ("X", 1, 1, 1), ("Z", 1, 1, 1)])))


if __name__ == "__main__":
    main()
