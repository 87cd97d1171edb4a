// Types for connect2d.js, the JavaScript client of connect2d-server. The answer types follow the
// server's /openapi.json.

/** One point: [x, y] (an array or a typed array of two) or {x, y}. */
export type PointLike = readonly [number, number] | Float64Array | Float32Array | { readonly x: number; readonly y: number };

/**
 * A point set: points, or two coordinate arrays (or typed arrays) of equal length. Coordinates
 * must be finite numbers; anything else is refused before sending (code invalid_points).
 */
export type Points = ReadonlyArray<PointLike> | { readonly x: ArrayLike<number>; readonly y: ArrayLike<number> };

/**
 * The codes this client sets itself; any other code is the server's error.code. timeout and
 * aborted are the codes of a StopError, the others those of a Connect2DError.
 */
export type ClientErrorCode =
  | 'network_error'
  | 'timeout'
  | 'aborted'
  | 'bad_response'
  | 'invalid_points'
  | 'invalid_option'
  | 'invalid_parameter'
  | 'invalid_image';

/**
 * Every failure but a stop (see StopError): a request the server rejected, a server that could
 * not be reached, an answer that is not what the API promises, input rejected before sending.
 */
export class Connect2DError extends Error {
  constructor(
    message: string,
    init?: { status?: number; code?: string; details?: Record<string, unknown>; retryAfter?: number; cause?: unknown },
  );
  readonly name: 'Connect2DError';
  /** HTTP status; 0 when no answer came (network error) or the input was rejected before sending. */
  status: number;
  /** The server's error.code (unauthorized, parse_error, too_many_points, collinear, queue_full, ...) or a ClientErrorCode. */
  code: ClientErrorCode | (string & {});
  /** The server's error.details (field, index, limits, ...); for input rejected here, field and index. */
  details: Record<string, unknown>;
  /** Seconds the server asked to wait (Retry-After), when it said. */
  retryAfter?: number;
}

/**
 * How a call stopped by its signal or its deadline rejects: as fetch does, with a DOMException
 * (`e instanceof DOMException`) named AbortError when the signal aborted, TimeoutError when
 * timeoutMs passed or the signal came from AbortSignal.timeout(). `code` is the client's code in
 * place of DOMException's legacy number, `cause` the signal's reason.
 */
export type StopError = Omit<DOMException, 'name' | 'code'> & { readonly cause?: unknown } & (
  | { readonly name: 'AbortError'; readonly code: 'aborted' }
  | { readonly name: 'TimeoutError'; readonly code: 'timeout' }
);

export interface ClientSettings {
  /** The daemon's origin, e.g. "http://127.0.0.1:8080"; '' (the default) for the page's own origin. */
  baseUrl?: string;
  /** Sent as "Authorization: Bearer TOKEN" (for a daemon started with --token). */
  token?: string;
  /**
   * Limit for a whole call, from checking and writing the points to the answer, retries and their
   * waits included; 0 or Infinity: none. Default 30000.
   */
  timeoutMs?: number;
  /** Further attempts after a 502, 503, 504 or a network error, with backoff (Retry-After honoured). Default 2. */
  retries?: number;
  /** The fetch function to use. Default globalThis.fetch. */
  fetch?: typeof globalThis.fetch;
}

export interface ReconstructOptions {
  /**
   * single (default): one closed curve through all points; components: one closed curve per
   * cluster, holes clockwise; curves: strokes as well as outlines, so curves may be open.
   */
  mode?: 'single' | 'components' | 'curves';
  delaunay?: 'auto' | 'subdiv2d' | 'cgal';
  /** Add result.stages: the edges of each stage. */
  stages?: boolean;
  /** Add result.fitted: denoised positions fitted along the curves found (GeoJSON then uses them). */
  denoise?: boolean;
  /**
   * auto (default): in single and components mode, stray points far from every curve are left off
   * the curves and listed in result.outliers; off: every point goes on a curve; a number: as auto,
   * the noise scale in input units (no point within 4 times it of a curve is an outlier).
   */
  noise?: 'auto' | 'off' | number;
  /** false leaves out stats.times_ms, so that equal requests get byte-identical answers. Default true. */
  times?: boolean;
  /** geojson: the answer is a FeatureCollection. Default json. */
  format?: 'json' | 'geojson';
  signal?: AbortSignal;
}

/** The image endpoint's query parameters (see /openapi.json for their ranges and defaults). */
export interface ImageParams {
  method?: 'silhouette' | 'edges';
  /** Default components, and curves for method edges (an edge that does not close stays a stroke). */
  mode?: 'components' | 'single' | 'curves';
  threshold?: number;
  invert?: boolean;
  largest_only?: boolean;
  spacing?: number;
  max_points?: number;
  canny_low?: number;
  canny_high?: number;
  /** The same as largest_only, max_points, canny_low and canny_high (one spelling or the other, not both). */
  largestOnly?: boolean;
  maxPoints?: number;
  cannyLow?: number;
  cannyHigh?: number;
  /** Up to 2^63 - 1: pass a bigint or a string of digits beyond Number.MAX_SAFE_INTEGER. */
  seed?: number | bigint | string;
  /** Add result.stages, edges indexing result.points (not with format geojson). */
  stages?: boolean;
  times?: boolean;
  /** geojson: the answer is a FeatureCollection in pixel coordinates. Default json. */
  format?: 'json' | 'geojson';
  signal?: AbortSignal;
}

export type ImageInput = Blob | ArrayBuffer | ArrayBufferView;

export interface Curve {
  /**
   * true: the last index connects back to the first. false (mode curves only): an open curve, a
   * stroke with two ends; an isolated point is an open curve of one index.
   */
  closed: boolean;
  /**
   * Indices into the points. A closed curve lists each vertex once, counter-clockwise for an outer
   * curve, clockwise for a hole (y up); an open curve runs from one end to the other.
   */
  indices: number[];
  /**
   * outer: it bounds a filled region from outside; hole: it cuts one out of the outer curve
   * around it; open: an open curve, which bounds nothing.
   */
  role: 'outer' | 'hole' | 'open';
  /** The index of the closed curve directly around this one (a hole's outer curve, an island's hole), or null. */
  parent: number | null;
}

/** Milliseconds per stage of the reconstruction (absent with options.times false). */
export interface StageTimes {
  delaunay: number;
  boundary_complex: number;
  enclosing_boundary: number;
  inflate: number;
  sculpture: number;
  repair: number;
  curves: number;
  total: number;
}

/** Counts and measures of a reconstruction. */
export interface Stats {
  points: number;
  distinct_points: number;
  /** The Delaunay engine used, and why auto chose it or left the other. */
  engine: 'subdiv2d' | 'cgal';
  fallback_reason?: string;
  triangles: number;
  hull_points: number;
  delaunay_flips: number;
  boundary_complex_edges: number;
  boundary_complex_components: number;
  pruned_edges: number;
  enclosing_triangles: number;
  inflated_triangles: number;
  sculptured_triangles: number;
  /** Edges exchanged by the repair, points it put on the curve, BC0 edges added to close it. */
  repairs: number;
  inserted: number;
  /** Edges replaced by the smooth reading of sparse samples (0 when the boundary needed none). */
  smoothed_edges: number;
  closing_edges: number;
  joined_holes: number;
  replaced_curves: number;
  open_curves: number;
  outliers: number;
  /** The total length of the curves. */
  boundary_length: number;
  times_ms?: StageTimes;
}

export interface Result {
  curves: Curve[];
  /** Points the heuristic could not put on a curve. */
  uncovered: number[];
  /** Stray points far from every curve, left off the curves (options.noise). */
  outliers: number[];
  /** Coinciding points as [dropped, kept]. */
  duplicates: [number, number][];
  stats: Stats;
  /**
   * With options.stages: index pairs per stage (boundary_complex, enclosing_boundary,
   * inflated_boundary, and sculptured_boundary: right after sculpturing, before the repair).
   */
  stages?: Record<string, [number, number][]>;
  /** With options.denoise: one [x, y] per input point, fitted along its curve. */
  fitted?: [number, number][];
}

export interface ImageResult extends Result {
  image: { width: number; height: number; channels: number; bit_depth: number; format: 'png' | 'jpeg' | 'bmp' | 'tiff' | 'webp' };
  /** The sampled points, pixel coordinates (x right, y down). */
  points: [number, number][];
  /** The mode the points were connected in: the one asked for, or the method's default. */
  mode: 'single' | 'components' | 'curves';
  spacing: number;
  sampling: Record<string, unknown>;
}

export type Position = [number, number];

export interface Feature {
  type: 'Feature';
  /**
   * A Polygon for an outer boundary, its holes as inner rings (exterior counter-clockwise, holes
   * clockwise in the coordinates as written); for an open curve a LineString from end to end, a
   * Point when it has one point, null when it has none; a MultiPoint for the uncovered points.
   */
  geometry:
    | { type: 'Polygon'; coordinates: Position[][] }
    | { type: 'LineString'; coordinates: Position[] }
    | { type: 'Point'; coordinates: Position }
    | { type: 'MultiPoint'; coordinates: Position[] }
    | null;
  /**
   * curve numbers the result's curve, indices follow the positions of the (exterior) ring; holes
   * and parent (the hole an island lies in, or null) are on outer boundaries; closed is false on
   * open curves.
   */
  properties:
    | { role: 'outer'; curve: number; indices: number[]; holes: { curve: number; indices: number[] }[]; parent: number | null }
    | { role: 'open'; curve: number; indices: number[]; closed: false }
    | { role: 'uncovered'; indices: number[] };
}

export interface FeatureCollection {
  type: 'FeatureCollection';
  features: Feature[];
}

export interface Health {
  status: string;
  /** The server's version (from /healthz). */
  version?: string;
  /** The Delaunay engines the server was built with (from /healthz). */
  engines?: Array<'subdiv2d' | 'cgal'>;
}

export interface Client {
  reconstruct(points: Points, options: ReconstructOptions & { format: 'geojson' }): Promise<FeatureCollection>;
  reconstruct(points: Points, options?: ReconstructOptions & { format?: 'json' }): Promise<Result>;
  /** A format known only at run time: either answer. */
  reconstruct(points: Points, options: ReconstructOptions): Promise<Result | FeatureCollection>;
  reconstructImage(image: ImageInput, params: ImageParams & { format: 'geojson' }): Promise<FeatureCollection>;
  reconstructImage(image: ImageInput, params?: ImageParams & { format?: 'json' }): Promise<ImageResult>;
  reconstructImage(image: ImageInput, params: ImageParams): Promise<ImageResult | FeatureCollection>;
  /** GET /healthz, one attempt. */
  health(options?: { signal?: AbortSignal }): Promise<Health>;
}

export function createClient(settings?: ClientSettings): Client;

export function reconstruct(
  points: Points,
  options: ReconstructOptions & ClientSettings & { format: 'geojson' },
): Promise<FeatureCollection>;
export function reconstruct(points: Points, options?: ReconstructOptions & ClientSettings & { format?: 'json' }): Promise<Result>;
export function reconstruct(points: Points, options: ReconstructOptions & ClientSettings): Promise<Result | FeatureCollection>;

export function reconstructImage(
  image: ImageInput,
  params: ImageParams & ClientSettings & { format: 'geojson' },
): Promise<FeatureCollection>;
export function reconstructImage(image: ImageInput, params?: ImageParams & ClientSettings & { format?: 'json' }): Promise<ImageResult>;
export function reconstructImage(image: ImageInput, params: ImageParams & ClientSettings): Promise<ImageResult | FeatureCollection>;

/**
 * The [x, y] vertices of each curve, in its order: a closed curve's without repeating the first,
 * an open curve's from one end to the other (never to be closed when drawn). With one argument,
 * uses result.points.
 */
export function polygons(points: Points, result: { curves: ReadonlyArray<{ indices: ArrayLike<number> }> }): Position[][];
export function polygons(result: ImageResult): Position[][];

/** The [x, y] end points of index pairs, such as result.stages.boundary_complex. */
export function segments(points: Points, edges: ReadonlyArray<readonly [number, number]>): [Position, Position][];

/** The FeatureCollection the server gives for format "geojson"; with one argument, uses result.points. */
export function toGeoJSON(
  points: Points,
  result: { curves: ReadonlyArray<{ closed?: boolean; indices: number[] }>; uncovered?: number[] },
): FeatureCollection;
export function toGeoJSON(result: ImageResult): FeatureCollection;
