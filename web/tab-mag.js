// @ts-check
// Tab 3, the magnetometer (design experiment): the fit card and the point cloud on the unit
// sphere, before and after, which the student turns with the mouse, touch or arrow keys.

import * as figures from './figures.js';
import { $, plotError } from './dom.js';
import { renderFit } from './results.js';

export function renderMag() {
  const out = renderFit('mag');
  const p = out?.plot;
  if (!p || !p.pointsBefore || !p.pointsAfter) return;
  figures.sphere($('plot-mag-sphere'), p.pointsBefore, p.pointsAfter, plotError('mag'));
}
