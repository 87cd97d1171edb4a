// The captions of the step-through of the stages: what each of the paper's stages is, with the
// counts the answer's stats give for it, and whether it is already the next stage.

import { STAGES } from './drawing.js';

/** The steps, in order: the stages of the answer (STAGES), then the final curve. */
export const STEPS = [...STAGES.map((s) => s.key), 'final'];

/** The caption of step `step` (an index into STEPS) for `result`, the answer (null while there is none). */
export function stepCaption(step, result) {
  const where = `${step + 1} of ${STEPS.length} · `;
  if (!result) return `${where}waiting for an answer`;
  if (!result.stages) return `${where}the stages are not available for this answer`;
  const s = result.stats ?? {};
  const plural = (n, word) => `${n} ${word}${n === 1 ? '' : 's'}`;
  const edges = (key) => result.stages[key].length;
  const same = (a, b) => edgeSet(result.stages[a]) === edgeSet(b === 'final' ? curveEdges(result) : result.stages[b]);
  const next = STEPS[step + 1];
  const sameNote = next && same(STEPS[step], next) ? ` (the same as the ${next === 'final' ? 'final curve' : 'next stage'} here)` : '';
  switch (STEPS[step]) {
    case 'boundary_complex':
      return `${where}BC0, the boundary complex: ${plural(edges('boundary_complex'), 'edge')} in ${plural(s.boundary_complex_components ?? 0, 'component')}${sameNote}`;
    case 'enclosing_boundary':
      return `${where}Enclosing boundary: ${plural(edges('enclosing_boundary'), 'edge')} around ${plural(s.enclosing_triangles ?? 0, 'triangle')}${sameNote}`;
    case 'inflated_boundary':
      return `${where}Inflated boundary: ${plural(edges('inflated_boundary'), 'edge')}, ${plural(s.inflated_triangles ?? 0, 'triangle')} added by inflating${sameNote}`;
    case 'sculptured_boundary':
      return `${where}Sculptured boundary: ${plural(edges('sculptured_boundary'), 'edge')} after sculpturing away ${plural(s.sculptured_triangles ?? 0, 'triangle')}${sameNote}`;
    default:
      return `${where}Final curve: ${plural(curveEdges(result).length, 'edge')}, `
        + (s.repairs || s.inserted
          ? `the repair of non-conforming vertices made ${plural(s.repairs ?? 0, 'edge exchange')} and put ${plural(s.inserted ?? 0, 'interior point')} on the curve`
          : 'no repair needed')
        + (s.smoothed_edges ? `; the samples are sparse, so the curve that turns least was read: ${plural(s.smoothed_edges, 'edge')} changed` : '');
  }
}

// The edges of the answer's curves, as the stages give theirs.
function curveEdges(result) {
  return result.curves.flatMap((c) => {
    const ix = c.indices;
    const path = ix.slice(1).map((b, k) => [ix[k], b]);
    return c.closed !== false && ix.length > 2 ? [...path, [ix.at(-1), ix[0]]] : path;
  });
}

const edgeSet = (edges) => edges.map(([a, b]) => (a < b ? `${a} ${b}` : `${b} ${a}`)).sort().join(',');
