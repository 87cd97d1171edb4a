// Code a web app would write against connect2d.d.ts; type-checked by declarations.test.mjs when
// the TypeScript compiler (tsc) is installed. Each @ts-expect-error line must stay an error.

import {
  Connect2DError,
  createClient,
  polygons,
  reconstruct,
  reconstructImage,
  segments,
  toGeoJSON,
  type FeatureCollection,
  type ImageResult,
  type Result,
  type StopError,
} from '../../client/js/connect2d.js';

export async function usage(file: File): Promise<void> {
  const client = createClient({ baseUrl: 'http://127.0.0.1:8080', token: 't', timeoutMs: 5000, retries: 1, fetch });
  const result: Result = await client.reconstruct([[0, 0], [1, 0], [1, 1]], { mode: 'components', stages: true });
  const strokes: Result = await client.reconstruct([[0, 0], [1, 0], [2, 1]], { mode: 'curves' });
  const ends: [number, number][] = strokes.curves.filter((c) => !c.closed).map((c) => [c.indices[0], c.indices[c.indices.length - 1]]);
  const mixed: Result = await client.reconstruct([[0, 0], { x: 1, y: 0 }, new Float64Array([1, 1])]);
  const geo: FeatureCollection = await client.reconstruct({ x: new Float64Array(3), y: [1, 2, 3] }, { format: 'geojson' });
  const image: ImageResult = await client.reconstructImage(file, { method: 'edges', seed: 5n, times: false });
  const lines: ImageResult = await client.reconstructImage(file, { method: 'edges', mode: 'curves' });
  const used: 'single' | 'components' | 'curves' = lines.mode;
  await reconstruct([{ x: 1, y: 2 }], { baseUrl: '', signal: AbortSignal.timeout(5), delaunay: 'cgal' });
  await reconstructImage(new ArrayBuffer(4), { invert: true, token: 'x', largest_only: true });
  const rings: [number, number][][] = polygons([[0, 0]], result);
  polygons(image);
  toGeoJSON(image);
  toGeoJSON([[0, 0]], mixed);
  segments([[0, 0]], result.stages?.boundary_complex ?? []);
  try {
    await client.health();
  } catch (e) {
    if (e instanceof Connect2DError) {
      const status: number = e.status;
      const code: string = e.code;
      const wait: number | undefined = e.retryAfter;
      console.log(status, code, e.details, wait);
    }
  }
  const strokeGeo: FeatureCollection = await client.reconstruct([[0, 0], [1, 0], [2, 1]], { mode: 'curves', format: 'geojson' });
  for (const f of strokeGeo.features) {
    if (f.geometry?.type === 'Point' && f.properties.role === 'open') console.log(f.geometry.coordinates[0], f.properties.closed);
    if (f.properties.role === 'outer') console.log(f.properties.holes.map((h) => h.curve), f.properties.parent);
  }
  console.log(geo.features[0]?.properties.role, rings, image.image.width, ends, used);
  const length: number = result.stats.boundary_length;
  const engine: 'subdiv2d' | 'cgal' = result.stats.engine;
  const took: number | undefined = result.stats.times_ms?.total;
  console.log(length, engine, took);
  const format: 'json' | 'geojson' = Math.random() < 0.5 ? 'json' : 'geojson';
  const either: Result | FeatureCollection = await client.reconstruct([[0, 0]], { format });
  if ('features' in either) console.log(either.features.length); else console.log(either.curves.length);
  try {
    await client.reconstruct([[0, 0]], { signal: AbortSignal.timeout(10) });
  } catch (e) {
    // As written for fetch.
    if (e instanceof DOMException && (e.name === 'AbortError' || e.name === 'TimeoutError')) console.log(e.message);
    const stop = e as StopError;
    if (stop.name === 'TimeoutError') {
      const code: 'timeout' = stop.code;
      console.log(code, stop.cause);
    }
    // @ts-expect-error a stop is a DOMException, never a Connect2DError
    if (e instanceof Connect2DError && e.name === 'AbortError') console.log(e.code);
  }
  const smoothed: number = result.stats.smoothed_edges;
  // @ts-expect-error fallback_reason is there only when the engine fell back
  const reason: string = result.stats.fallback_reason;
  console.log(smoothed, reason);
  const standaloneGeo: FeatureCollection = await reconstruct([[0, 0]], { baseUrl: '', format: 'geojson' });
  const imageGeo: FeatureCollection = await client.reconstructImage(file, { format: 'geojson' });
  console.log(standaloneGeo.features, imageGeo.features);
  // @ts-expect-error format geojson gives a FeatureCollection, not a Result
  const notResult: Result = await client.reconstruct([[0, 0]], { format: 'geojson' });
  // @ts-expect-error nor for the standalone function
  const notResultEither: Result = await reconstruct([[0, 0]], { format: 'geojson' });
  // @ts-expect-error nor for an image
  const notImage: ImageResult = await reconstructImage(file, { format: 'geojson' });
  console.log(notResult, notResultEither, notImage);

  // @ts-expect-error not a mode
  await client.reconstruct([[0, 0]], { mode: 'all' });
  // @ts-expect-error a client setting belongs to createClient()
  await client.reconstruct([[0, 0]], { baseUrl: 'http://elsewhere' });
  await client.reconstructImage(file, { largestOnly: true, maxPoints: 5000 });
  // @ts-expect-error not an image parameter
  await client.reconstructImage(file, { largest: true });
  // @ts-expect-error a union format is not known to give a Result
  const notSure: Result = await client.reconstruct([[0, 0]], { format });
  console.log(notSure);
  // @ts-expect-error stats are declared, not any record
  console.log(result.stats.no_such_count.toFixed());
  // @ts-expect-error points are numbers
  await client.reconstruct([['0', '0']]);
}
