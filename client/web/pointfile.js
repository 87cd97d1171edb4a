// Reads point files in the formats `connect2d reconstruct` reads (core/io/src/points.cpp), so that
// a file that works on the command line works here, and a bad one is refused with its line.
//
//   text: one point per line, two numbers separated by spaces, tabs or one comma; '#' starts a
//         comment; a first line of two words ("x y") is a header
//   JSON: {"points": [[x, y], ...]}, {"x": [...], "y": [...]} or [[x, y], ...]

export class PointFileError extends Error {
  constructor(message, line) {
    super(message);
    this.name = 'PointFileError';
    this.line = line;
  }
}

const NUMBER = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;

function finite(value, where) {
  if (typeof value !== 'number' || !Number.isFinite(value)) {
    throw new PointFileError(`${where}: expected a finite number, found ${JSON.stringify(value)}`);
  }
  return value;
}

function fromJson(doc) {
  const list = Array.isArray(doc) ? doc : doc && typeof doc === 'object' ? doc.points : undefined;
  if (Array.isArray(list)) {
    return list.map((p, i) => {
      if (!Array.isArray(p) || p.length !== 2) throw new PointFileError(`points[${i}]: expected [x, y]`);
      return [finite(p[0], `points[${i}][0]`), finite(p[1], `points[${i}][1]`)];
    });
  }
  if (doc && typeof doc === 'object' && Array.isArray(doc.x) && Array.isArray(doc.y)) {
    if (doc.x.length !== doc.y.length) {
      throw new PointFileError(`x has ${doc.x.length} values and y ${doc.y.length}; they must be as many`);
    }
    return doc.x.map((x, i) => [finite(x, `x[${i}]`), finite(doc.y[i], `y[${i}]`)]);
  }
  throw new PointFileError('expected {"points": [[x, y], ...]}, {"x": [...], "y": [...]} or [[x, y], ...]');
}

// A line of exactly two numbers, with the newline after it: most point files are only such lines,
// and one sticky pattern over the whole text reads 50,000 of them in half the time that splitting
// them line by line takes. A file with anything else (a header, a comment, a mistake) is read by
// fromText(), which names the line at fault.
const PLAIN_NUMBER = '[+-]?(?:\\d+\\.?\\d*|\\.\\d+)(?:[eE][+-]?\\d+)?';
const PLAIN_LINE = new RegExp(`[ \\t]*(${PLAIN_NUMBER})(?:[ \\t]*,[ \\t]*|[ \\t]+)(${PLAIN_NUMBER})[ \\t\\r]*(?:\\n|$)`, 'y');

function fromPlainLines(text) {
  const points = [];
  PLAIN_LINE.lastIndex = 0;
  while (PLAIN_LINE.lastIndex < text.length) {
    const m = PLAIN_LINE.exec(text);
    if (!m) return null;
    const x = Number(m[1]);
    const y = Number(m[2]);
    if (!Number.isFinite(x) || !Number.isFinite(y)) return null;
    points.push([x, y]);
  }
  return points;
}

function fromText(text) {
  const points = [];
  let firstDataLine = true;
  const lines = text.split('\n');
  for (let i = 0; i < lines.length; i++) {
    let line = lines[i];
    // Most lines of a large file are plain "x y": skip the replacements they do not need.
    const hash = line.indexOf('#');
    if (hash >= 0) line = line.slice(0, hash);
    line = line.trim();
    if (line === '') continue;
    // The same fields either way; the alternation costs five times as much on lines without commas.
    const fields = line.includes(',') ? line.split(/\s*,\s*|\s+/) : line.split(/\s+/);
    const header = firstDataLine && fields.length === 2 && !NUMBER.test(fields[0]) && !NUMBER.test(fields[1]);
    firstDataLine = false;
    if (header) continue;
    if (fields.length !== 2 || !NUMBER.test(fields[0]) || !NUMBER.test(fields[1])) {
      throw new PointFileError(`line ${i + 1}: expected two numbers "x y", found "${line.slice(0, 48)}"`, i + 1);
    }
    const p = [Number(fields[0]), Number(fields[1])];
    if (!Number.isFinite(p[0]) || !Number.isFinite(p[1])) {
      throw new PointFileError(`line ${i + 1}: number out of range`, i + 1);
    }
    points.push(p);
  }
  return points;
}

/** The points in `text`; throws PointFileError naming the line or field at fault. */
export function parsePoints(text) {
  const body = text.replace(/^\uFEFF/, '');
  const first = body.trimStart()[0];
  if (first === '{' || first === '[') {
    let doc;
    try {
      doc = JSON.parse(body);
    } catch (error) {
      throw new PointFileError(`not valid JSON: ${error.message}`);
    }
    return fromJson(doc);
  }
  return fromPlainLines(body) ?? fromText(body);
}
