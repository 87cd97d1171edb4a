// A minimal PNG encoder (8-bit gray, no interlacing), so that the image tests draw their pictures
// instead of keeping binary files.

import { deflateSync } from 'node:zlib';

const CRC_TABLE = (() => {
  const table = new Uint32Array(256);
  for (let n = 0; n < 256; ++n) {
    let c = n;
    for (let k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    table[n] = c >>> 0;
  }
  return table;
})();

function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) c = CRC_TABLE[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

function chunk(type, data) {
  const out = Buffer.alloc(12 + data.length);
  out.writeUInt32BE(data.length, 0);
  out.write(type, 4, 'ascii');
  data.copy(out, 8);
  out.writeUInt32BE(crc32(out.subarray(4, 8 + data.length)), 8 + data.length);
  return out;
}

/**
 * A gray PNG of `width` x `height` whose pixel (x, y) is `shade(x, y)` (0-255).
 * @returns {Uint8Array}
 */
export function grayPng(width, height, shade) {
  const header = Buffer.alloc(13);
  header.writeUInt32BE(width, 0);
  header.writeUInt32BE(height, 4);
  header[8] = 8; // bit depth
  header[9] = 0; // colour type: gray
  // compression, filter and interlace methods stay 0
  const rows = Buffer.alloc((width + 1) * height);
  for (let y = 0; y < height; ++y) {
    rows[y * (width + 1)] = 0; // filter type: none
    for (let x = 0; x < width; ++x) rows[y * (width + 1) + 1 + x] = shade(x, y);
  }
  const png = Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk('IHDR', header),
    chunk('IDAT', deflateSync(rows)),
    chunk('IEND', Buffer.alloc(0)),
  ]);
  // A copy, so that `.buffer` holds this image alone (a small Buffer shares a pooled one).
  return new Uint8Array(png);
}

/** A white square ring (a frame with a square hole) on black: one outer curve and one hole. */
export function framePng() {
  return grayPng(64, 48, (x, y) => {
    const inOuter = x >= 12 && x < 52 && y >= 8 && y < 40;
    const inHole = x >= 24 && x < 40 && y >= 18 && y < 30;
    return inOuter && !inHole ? 255 : 0;
  });
}
